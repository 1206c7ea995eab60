#include "apps/cli_values.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "common/errors.h"

namespace ecpd::apps {

Eigen::VectorXd parseCsvVector(const std::string& text, const std::string& flag) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  int index = 0;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (item.empty() || used != item.size() || !std::isfinite(v))
      throw InputError(
          fmt::format("{}: entry {} ('{}') is not a finite number; expected "
                      "comma-separated numbers like 0,-1,0",
                      flag, index, item));
    values.push_back(v);
    ++index;
  }
  if (values.empty() || (!text.empty() && text.back() == ','))
    throw InputError(fmt::format("{}: '{}' is not a comma-separated list of numbers", flag, text));
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace ecpd::apps
