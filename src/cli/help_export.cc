#include "src/cli/help_export.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

#include "src/cli/command_registry.h"

namespace proofline::cli {
namespace {

// Every command of the tree with its path ("" for the program, "diff claim").
struct Node {
  std::string path;
  const CLI::App* app;
};

std::vector<const CLI::App*> children(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App*) { return true; });
}

void collect(const CLI::App& app, const std::string& path, std::vector<Node>* out) {
  out->push_back({path, &app});
  for (const CLI::App* child : children(app)) {
    collect(*child, path.empty() ? child->get_name() : path + " " + child->get_name(), out);
  }
}

std::vector<Node> nodes(const CLI::App& app) {
  std::vector<Node> out;
  collect(app, "", &out);
  return out;
}

std::string words_of(const CLI::App& app) {
  std::string words;
  for (const CLI::App* child : children(app)) words += child->get_name() + " ";
  for (const std::string& name : option_names(app)) words += name + " ";
  if (!words.empty()) words.pop_back();
  return words;
}

std::string function_name(const CLI::App& app) {
  std::string name = "_" + app.get_name();
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

// The loop that walks the words typed so far to the deepest command named.
std::string path_walk(const std::vector<Node>& all, const char* word_expression) {
  std::ostringstream out;
  out << "    case \"$cmdpath:" << word_expression << "\" in\n";
  for (const Node& node : all) {
    for (const CLI::App* child : children(*node.app)) {
      const std::string next =
          node.path.empty() ? child->get_name() : node.path + " " + child->get_name();
      out << "      \"" << node.path << ":" << child->get_name() << "\") cmdpath=\"" << next
          << "\" ;;\n";
    }
  }
  out << "    esac\n";
  return out.str();
}

// One UTF-8 character at text[i] as groff's \[uXXXX] (advancing i past it), so
// the page is ASCII and formats without preconv.
std::string roff_unicode(const std::string& text, std::size_t& i) {
  const unsigned char lead = static_cast<unsigned char>(text[i]);
  const int length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
  unsigned code = length == 1 ? lead : lead & (0x7F >> length);
  for (int k = 1; k < length && i + 1 < text.size(); ++k) {
    code = (code << 6) | (static_cast<unsigned char>(text[++i]) & 0x3F);
  }
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "\\[u%04X]", code);
  return buffer;
}

std::string roff(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      out += roff_unicode(text, i);
    } else if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else if ((c == '.' || c == '\'') && (i == 0 || text[i - 1] == '\n')) {
      out += "\\&";
      out += c;
    } else {
      out += c;
    }
  }
  return out;
}

std::string upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

// The options that take a value, by how their value completes: "words:W1 W2",
// "ids" or "files"; shell `case` patterns, one per kind.
struct ValueCases {
  std::map<std::string, std::string> words;  // option -> its words
  std::vector<std::string> ids;
  std::vector<std::string> files;
};

ValueCases value_cases(const std::vector<Node>& all, const CompletionHints& hints) {
  ValueCases cases;
  std::set<std::string> seen;
  for (const Node& node : all) {
    for (const CLI::Option* option : node.app->get_options()) {
      if (option->get_type_size() == 0 || option->get_lnames().empty()) continue;
      for (const std::string& lname : option->get_lnames()) {
        const std::string name = "--" + lname;
        if (!seen.insert(name).second) continue;
        if (hints.option_values.count(name)) {
          cases.words[name] = hints.option_values.at(name);
        } else if (name == hints.ids_option) {
          cases.ids.push_back(name);
        } else {
          cases.files.push_back(name);
        }
      }
    }
  }
  return cases;
}

std::string joined_patterns(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : "|") + name;
  return text;
}

// The commands whose positionals are ids, and those whose positionals are files.
std::pair<std::vector<std::string>, std::vector<std::string>> positional_commands(
    const std::vector<Node>& all, const CompletionHints& hints) {
  std::vector<std::string> ids, files;
  for (const Node& node : all) {
    for (const CLI::Option* option : node.app->get_options()) {
      if (!option->get_lnames().empty() || !option->get_snames().empty()) continue;
      const std::string name = option->get_name();
      const bool id = std::find(hints.id_positionals.begin(), hints.id_positionals.end(), name) !=
                      hints.id_positionals.end();
      if (id) ids.push_back("\"" + node.path + "\"");
      if (name == "FILE") files.push_back("\"" + node.path + "\"");
    }
  }
  return {ids, files};
}

}  // namespace

std::string bash_completion(const CLI::App& app, const CompletionHints& hints) {
  const std::vector<Node> all = nodes(app);
  const std::string name = function_name(app);
  std::ostringstream out;
  out << "# bash completion for " << app.get_name() << ", generated by `" << app.get_name()
      << " completion bash`.\n"
      << name << "() {\n"
      << "  local cur=${COMP_WORDS[COMP_CWORD]} cmdpath=\"\" i words=\"\"\n"
      << "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      << path_walk(all, "${COMP_WORDS[i]}") << "  done\n";
  const ValueCases values = value_cases(all, hints);
  const auto [id_commands, file_commands] = positional_commands(all, hints);
  const bool ids = !hints.ids_command.empty();
  if (ids) {
    // The ids from the ledger the line names (--ledger X), else the default one.
    out << "  local ledger=()\n"
        << "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
        << "    [[ ${COMP_WORDS[i]} == --ledger ]] && ledger=(--ledger \"${COMP_WORDS[i+1]}\")\n"
        << "  done\n";
  }
  const std::string id_words =
      "$(" + app.get_name() + " \"${ledger[@]}\" " + hints.ids_command + " 2>/dev/null)";
  out << "  local prev=\"\"\n"
      << "  ((COMP_CWORD > 1)) && prev=${COMP_WORDS[COMP_CWORD-1]}\n"
      << "  case \"$prev\" in\n";
  for (const auto& [name, words] : values.words) {
    out << "    " << name << ") local head=\"\"; [[ $cur == *,* ]] && head=${cur%,*},\n"
        << "      COMPREPLY=($(compgen -P \"$head\" -W \"" << words << "\" -- \"${cur##*,}\"))"
        << "; return ;;\n";
  }
  if (ids && !values.ids.empty()) {
    out << "    " << joined_patterns(values.ids) << ") COMPREPLY=($(compgen -W \"" << id_words
        << "\" -- \"$cur\")); return ;;\n";
  }
  if (!values.files.empty()) {
    out << "    " << joined_patterns(values.files)
        << ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n";
  }
  out << "  esac\n"
      << "  case \"$cmdpath\" in\n";
  for (const Node& node : all) {
    out << "    \"" << node.path << "\") words=\"" << words_of(*node.app) << "\" ;;\n";
  }
  out << "  esac\n";
  if (!file_commands.empty() || (ids && !id_commands.empty())) {
    out << "  if [[ $cur != -* ]]; then\n    case \"$cmdpath\" in\n";
    if (ids && !id_commands.empty()) {
      out << "      " << joined_patterns(id_commands) << ") words=\"$words " << id_words
          << "\" ;;\n";
    }
    if (!file_commands.empty()) {
      out << "      " << joined_patterns(file_commands)
          << ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n";
    }
    out << "    esac\n  fi\n";
  }
  out << "  COMPREPLY=($(compgen -W \"$words\" -- \"$cur\"))\n"
      << "}\n"
      << "complete -o default -F " << name << " " << app.get_name() << "\n";
  return out.str();
}

std::string zsh_completion(const CLI::App& app, const CompletionHints& hints) {
  const std::vector<Node> all = nodes(app);
  const std::string name = function_name(app);
  std::ostringstream out;
  out << "#compdef " << app.get_name() << "\n"
      << "# zsh completion for " << app.get_name() << ", generated by `" << app.get_name()
      << " completion zsh`.\n"
      << name << "() {\n"
      << "  local cmdpath=\"\" i\n"
      << "  local -a candidates\n"
      << "  for ((i = 2; i < CURRENT; i++)); do\n"
      << path_walk(all, "${words[i]}") << "  done\n";
  const ValueCases values = value_cases(all, hints);
  const auto [id_commands, file_commands] = positional_commands(all, hints);
  const bool ids = !hints.ids_command.empty();
  const std::string id_words =
      "${(f)\"$(" + app.get_name() + " " + hints.ids_command + " 2>/dev/null)\"}";
  out << "  case \"${words[CURRENT-1]}\" in\n";
  for (const auto& [name, words] : values.words) {
    out << "    " << name << ") compadd -q -S , -- " << words << "; return ;;\n";
  }
  if (ids && !values.ids.empty()) {
    out << "    " << joined_patterns(values.ids) << ") compadd -- " << id_words << "; return ;;\n";
  }
  if (!values.files.empty()) {
    out << "    " << joined_patterns(values.files) << ") _files; return ;;\n";
  }
  out << "  esac\n"
      << "  case \"$cmdpath\" in\n";
  for (const Node& node : all) {
    out << "    \"" << node.path << "\") candidates=(" << words_of(*node.app) << ") ;;\n";
  }
  out << "  esac\n";
  if (ids && !id_commands.empty()) {
    out << "  case \"$cmdpath\" in " << joined_patterns(id_commands) << ") candidates+=("
        << id_words << ") ;; esac\n";
  }
  if (!file_commands.empty()) {
    out << "  case \"$cmdpath\" in " << joined_patterns(file_commands) << ") _files ;; esac\n";
  }
  out << "  compadd -- $candidates\n"
      << "}\n"
      << name << " \"$@\"\n";
  return out.str();
}

std::string man_page(const CLI::App& app, const std::string& exit_status,
                     const std::string& sections) {
  const std::string program = app.get_name();
  std::ostringstream out;
  out << ".\\\" Generated by `" << program << " man` from the program's command definitions.\n"
      << ".TH " << upper(program) << " 1 \"\" \"" << program << "\" \"User Commands\"\n"
      << ".SH NAME\n"
      << roff(program) << " \\- " << roff(app.get_description()) << "\n"
      << ".SH SYNOPSIS\n"
      << ".B " << roff(program) << "\n[\\fIOPTIONS\\fR] \\fICOMMAND\\fR [\\fIARGS\\fR]\n"
      << ".SH DESCRIPTION\n"
      << roff(app.get_description()) << ". Every command takes \\fB\\-\\-help\\fR.\n"
      << ".SH OPTIONS\n";
  auto options = [&](const CLI::App& command) {
    for (const CLI::Option* option : command.get_options()) {
      std::string names;
      for (const std::string& n : option->get_snames()) names += (names.empty() ? "-" : ", -") + n;
      for (const std::string& n : option->get_lnames()) {
        names += (names.empty() ? "--" : ", --") + n;
      }
      if (names.empty()) names = option->get_name();  // a positional
      out << ".TP\n.B " << roff(names);
      if (option->get_type_size() != 0 && !option->get_lnames().empty()) {
        out << " \\fI" << roff(option->get_type_name()) << "\\fR";
      }
      out << "\n" << roff(option->get_description()) << "\n";
    }
  };
  options(app);
  out << ".SH COMMANDS\n";
  for (const Node& node : nodes(app)) {
    if (node.path.empty()) continue;
    out << ".SS \"" << roff(program + " " + node.path) << "\"\n"
        << roff(node.app->get_description()) << "\n";
    options(*node.app);
  }
  out << ".SH \"EXIT STATUS\"\n"
      << exit_status << sections << ".SH \"SEE ALSO\"\n"
      << roff(program) << " \\fBcompletion bash\\fR | \\fBcompletion zsh\\fR (shell completion)\n";
  return out.str();
}

void add_help_export_commands(CLI::App& app, const std::string& exit_status,
                              const std::string& man_sections, const CompletionHints& hints) {
  CLI::App* root = &app;
  auto shell = std::make_shared<std::string>();
  CLI::App* completion = app.add_subcommand(
      "completion", "Print a shell completion script: `source <(" + app.get_name() +
                        " completion bash)`, or save the zsh one as _" + app.get_name() +
                        " on $fpath");
  completion->add_option("SHELL", *shell, "bash or zsh")
      ->required()
      ->check(CLI::IsMember({"bash", "zsh"}));
  set_run(*completion, [root, shell, hints] {
    std::cout << (*shell == "bash" ? bash_completion(*root, hints) : zsh_completion(*root, hints));
    return 0;
  });
  CLI::App* man = app.add_subcommand(
      "man", "Print the man page (roff): `" + app.get_name() + " man | man -l -`");
  set_run(*man, [root, exit_status, man_sections] {
    std::cout << man_page(*root, exit_status, man_sections);
    return 0;
  });
}

}  // namespace proofline::cli
