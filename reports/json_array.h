#pragma once
// A JSON array with one record per element of a list (a report's joints, bodies, scenarios, …).
#include <nlohmann/json.hpp>

namespace ecpd::reports {

// [record(e) for each element e of items, in order].
template <class Items, class Record>
nlohmann::json jsonArray(const Items& items, const Record& record) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& e : items) a.push_back(record(e));
  return a;
}

}  // namespace ecpd::reports
