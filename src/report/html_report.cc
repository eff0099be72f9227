#include "src/report/html_report.h"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm-extension_api.h>
#include <cmark-gfm.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "src/common/atomic_file.h"
#include "src/plot/svg_plot.h"

namespace proofline::report {
namespace {

constexpr const char* kStyle = R"(
body { font-family: "DejaVu Sans", sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; }
code { font-family: "DejaVu Sans Mono", monospace; font-size: 0.88em; word-break: break-all; }
pre { background: #f7f7f7; padding: 0.6em; overflow-x: auto; }
blockquote { border-left: 4px solid #ccc; margin-left: 0; padding-left: 1em; color: #444; }
.plot svg { max-width: 100%; height: auto; }
)";

// Markdown (GitHub flavour: tables) to HTML; raw HTML passes through, which is safe
// here because the report escapes every text that came from a claim or an agent.
std::string markdown_to_html(const std::string& markdown) {
  cmark_gfm_core_extensions_ensure_registered();
  std::unique_ptr<cmark_parser, void (*)(cmark_parser*)> parser(cmark_parser_new(CMARK_OPT_UNSAFE),
                                                                cmark_parser_free);
  cmark_syntax_extension* table = cmark_find_syntax_extension("table");
  if (!table || !cmark_parser_attach_syntax_extension(parser.get(), table)) {
    throw std::runtime_error("cmark-gfm has no table extension");
  }
  cmark_parser_feed(parser.get(), markdown.data(), markdown.size());
  std::unique_ptr<cmark_node, void (*)(cmark_node*)> document(cmark_parser_finish(parser.get()),
                                                              cmark_node_free);
  char* html = cmark_render_html(document.get(), CMARK_OPT_UNSAFE,
                                 cmark_parser_get_syntax_extensions(parser.get()));
  std::string out(html);
  std::free(html);
  return out;
}

}  // namespace

std::string render_html_report(const ReportInput& input, ReportOptions options) {
  options.inline_plots = true;
  const RenderedReport report = render_claims_report(input, options);
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"generator\" content=\"proofline report --html\">\n"
         "<title>Claims report</title>\n<style>" +
         std::string(kStyle) + "</style>\n</head>\n<body>\n" + markdown_to_html(report.markdown) +
         "</body>\n</html>\n";
}

void write_html_report(const std::string& path, const ReportInput& input, ReportOptions options) {
  write_file_atomically(path, render_html_report(input, std::move(options)));
}

}  // namespace proofline::report
