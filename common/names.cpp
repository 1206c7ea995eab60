#include "common/names.h"

#include <array>
#include <cctype>

#include "common/input_file.h"

namespace ecpd {

std::optional<std::string> fileNameProblem(const std::string& name) {
  // What ecpd itself writes in an output folder beside the scenario folders.
  static const std::array<const char*, 10> reserved{
      "report.html",  "report.pdf", "verification.json", "tuning.json", "tuned.yaml",
      "verification", "before",     "runs.sqlite",       "worst",       "counterexamples"};
  if (name.empty()) return "is empty; expected 1–100 characters of A–Z a–z 0–9 . _ + -";
  if (name.size() > 100) return "is longer than 100 characters";
  if (!std::isalnum(static_cast<unsigned char>(name[0])))
    return "must start with a letter or a digit (it names an output folder)";
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' ||
          c == '-'))
      return "may hold only A–Z a–z 0–9 . _ + - (it names an output folder)";
  for (const char* r : reserved)
    if (name == r) return "is the name of a file ecpd writes beside the scenario folders";
  return std::nullopt;
}

std::optional<std::string> modelNameProblem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.size() > 200) return "is longer than 200 bytes";
  if (!isValidUtf8(name)) return "is not UTF-8 text";
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return "holds a control character (a newline, a tab...)";
    if (c == ',' || c == '"') return "holds a comma or a double quote (it heads a CSV column)";
  }
  return std::nullopt;
}

}  // namespace ecpd
