#include "src/report/html_report.h"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm-extension_api.h>
#include <cmark-gfm.h>

#include <cstdlib>
#include <functional>
#include <memory>
#include <stdexcept>

#include "src/plot/svg_plot.h"
#include "src/report/html_markup.h"
#include "src/report/report_files.h"

namespace proofline::report {
namespace {

// Wide tables scroll inside their own container, never the page; hashes and times
// are unbreakable monospace tokens (full value on hover); each status has a class
// and a colour, and its name is always written, so it reads without colour too.
constexpr const char* kStyle = R"(
body { font-family: "DejaVu Sans", sans-serif; max-width: 1200px; margin: 2em auto;
       padding: 0 1em; line-height: 1.45; color: #222; overflow-wrap: anywhere; }
.table-wrap { max-width: 100%; overflow-x: auto; margin: 0.5em 0 1em; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top;
         overflow-wrap: normal; }
th { background: #f2f2f2; }
code { font-family: "DejaVu Sans Mono", monospace; font-size: 0.88em; overflow-wrap: anywhere; }
code.hash, .time { font-family: "DejaVu Sans Mono", monospace; white-space: nowrap;
                   overflow-wrap: normal; }
pre { background: #f7f7f7; padding: 0.6em; overflow-x: auto; }
blockquote { border-left: 4px solid #ccc; margin-left: 0; padding-left: 1em; color: #444; }
.plot { text-align: center; margin: 1em auto; max-width: 100%; overflow-x: auto; }
.plot svg { width: 100%; max-width: 1100px; height: auto; }
.status { padding: 0 0.3em; border-radius: 3px; border: 1px solid currentColor; }
.status-confirmed { color: #1a6b2a; background: #e6f4e9; }
.status-broken { color: #a11d1d; background: #fbe9e9; }
.status-contested { color: #8a4b00; background: #fff1dc; }
.status-inconclusive { color: #4a4a8a; background: #ececf8; }
.status-incomplete { color: #555; background: #eee; }
a.permalink { color: #999; text-decoration: none; font-size: 0.8em; margin-left: 0.3em; }
a.permalink:hover { color: #222; }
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

std::string html_head() {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"generator\" content=\"proofline report --html\">\n"
         "<title>Claims report</title>\n<style>" +
         std::string(kStyle) + "</style>\n</head>\n<body>\n";
}

constexpr const char* kTail = "</body>\n</html>\n";

// The report part by part as HTML: each part's Markdown is converted on the thread
// that rendered it. A report's tables come only from claims_report, whose cells
// escape "<": the only "<table" and "</table>" in the HTML are the ones cmark writes,
// and no table (nor any other block) runs from one part into the next.
void render_html_parts(const ReportInput& input, ReportOptions options,
                       const std::function<void(const std::string&)>& emit) {
  options.inline_plots = true;
  cmark_gfm_core_extensions_ensure_registered();  // once, before any thread parses
  render_report_parts(
      input, options, [&](ReportPart& part) { emit(part.markdown); },
      [](ReportPart& part) {
        part.markdown = wrap_tables(classify_statuses(markdown_to_html(part.markdown)));
      });
}

}  // namespace

std::string render_html_report(const ReportInput& input, ReportOptions options) {
  std::string html = html_head();
  render_html_parts(input, std::move(options), [&](const std::string& part) { html += part; });
  return html + kTail;
}

void write_html_report(const std::string& path, const ReportInput& input, ReportOptions options) {
  OutputFiles files;
  files.open_main(path);
  files.write_main(html_head());
  render_html_parts(input, std::move(options),
                    [&](const std::string& part) { files.write_main(part); });
  files.write_main(kTail);
  files.commit();
}

}  // namespace proofline::report
