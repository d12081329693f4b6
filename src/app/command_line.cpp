#include "gransph/app/command_line.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gransph {

namespace {

bool error(const std::string& what) {
  std::fprintf(stderr, "gransph: error: %s\n", what.c_str());
  return false;
}

/// An option name: a dash and a letter ("-1", "-.5" and "-2e3" are values).
bool is_option(const std::string& t) { return t.size() > 1 && t[0] == '-' && std::isalpha(static_cast<unsigned char>(t[1])); }

/// Every option takes at most one value: a word after an option's value, or before the first
/// option, is a mistake PETSc would ignore. `where` names the source for the message.
bool check_tokens(const std::vector<std::string>& tokens, const std::string& where) {
  std::string last;
  int values = 0;
  for (const auto& t : tokens) {
    if (is_option(t)) {
      last = t, values = 0;
      continue;
    }
    if (last.empty() || ++values > 1)
      return error("unexpected word '" + t + "'" + where +
                   (last.empty() ? std::string(" (not an option)") : " after " + last + " (an option takes one value)"));
  }
  return true;
}

/// The whole file, or an error naming it: missing, a directory, empty, or not text.
bool read_text(const std::string& opt, const std::string& path, const std::string& named_in, std::string& text) {
  const std::string where = "option " + opt + (named_in.empty() ? "" : " in '" + named_in + "'");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return error(where + ": '" + path + "' is a directory, not an options file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return error(where + ": cannot read file '" + path + "'");
  std::ostringstream all;
  all << in.rdbuf();
  text = all.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return error(where + ": file '" + path + "' is empty");
  for (unsigned char c : text)
    if (c == 0 || (c < 32 && c != '\n' && c != '\r' && c != '\t'))
      return error(where + ": file '" + path + "' is not a text file");
  return true;
}

/// PETSc's YAML options: "key: value" lines (nested keys indented by spaces), sequences "- ...",
/// comments. Tabs in the indentation and lines of neither form are refused with the line.
bool check_yaml(const std::string& path, const std::string& text) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto hash = line.find('#');
    std::string body = hash == std::string::npos ? line : line.substr(0, hash);
    const auto first = body.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    if (body[first] == '\t')
      return error("option -options_file_yaml: '" + path + "' line " + std::to_string(n) +
                   ": a tab in the indentation (YAML indents with spaces)");
    std::string rest = body.substr(first);
    if (rest == "---" || rest == "...") continue;
    if (rest.rfind("- ", 0) == 0 || rest == "-") continue;  // a sequence item
    const auto colon = rest.find(':');
    bool key_ok = colon != std::string::npos && colon > 0 && (colon + 1 == rest.size() || rest[colon + 1] == ' ');
    for (std::size_t i = 0; key_ok && i < colon; ++i) {
      const unsigned char c = static_cast<unsigned char>(rest[i]);
      key_ok = std::isalnum(c) || c == '_' || c == '-' || c == '.';
    }
    if (!key_ok)
      return error("option -options_file_yaml: '" + path + "' line " + std::to_string(n) + ": '" + rest +
                   "' is not 'key: value'");
  }
  return true;
}

bool check_options_file(const std::string& opt, const std::string& path, const std::string& named_in, int depth) {
  std::string text;
  if (!read_text(opt, path, named_in, text)) return false;
  if (opt == "-options_file_yaml") return check_yaml(path, text);
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) tokens.push_back(w);
    if (!check_tokens(tokens, " in '" + path + "' line " + std::to_string(n))) return false;
    // Files named in turn, as PETSc reads them: relative to the working directory.
    if (tokens.size() == 2 && (tokens[0] == "-options_file" || tokens[0] == "-options_file_yaml") && depth < 8 &&
        !check_options_file(tokens[0], tokens[1], path, depth + 1))
      return false;
  }
  return true;
}

}  // namespace

bool check_command_line(int argc, char** argv) {
  std::vector<std::string> tokens(argv + 1, argv + argc);
  if (!check_tokens(tokens, " on the command line")) return false;
  for (std::size_t i = 0; i + 1 < tokens.size(); ++i)
    if ((tokens[i] == "-options_file" || tokens[i] == "-options_file_yaml") &&
        !check_options_file(tokens[i], tokens[i + 1], "", 0))
      return false;
  return true;
}

}  // namespace gransph
