#include "falsification/run_store.h"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "common/errors.h"

namespace ecpd::falsification {
namespace {

// An SQL identifier that stays an identifier whatever the name holds (double quotes doubled).
std::string identifier(const std::string& name) {
  std::string out = "\"";
  for (char c : name) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string joinU(const std::vector<double>& u) {
  std::string out;
  for (double x : u) out += (out.empty() ? "" : " ") + fmt::format("{:.17g}", x);
  return out;
}

std::vector<double> splitU(const std::string& text) {
  std::vector<double> u;
  std::istringstream in(text);
  for (std::string word; in >> word;) u.push_back(std::strtod(word.c_str(), nullptr));
  return u;
}

}  // namespace

std::string specFingerprint(const FalsifySpec& spec) {
  std::string f = fmt::format(
      "design={} runs={} seed={} evaluations={} starts={} algorithm={} requirements=", spec.design,
      spec.runs, spec.seed, spec.evaluations, spec.starts, spec.algorithm);
  for (const auto& r : spec.requirements) f += r + ",";
  for (const auto& d : spec.dims) {
    f += fmt::format("\n{} [{:.17g}, {:.17g}] map={}", d.name, d.lo, d.hi, static_cast<int>(d.map));
    for (const auto& c : d.choices) f += " " + c;
  }
  f += fmt::format("\ncone [{:.17g}, {:.17g}, {:.17g}]\nbase:\n", spec.cone_axis.x(),
                   spec.cone_axis.y(), spec.cone_axis.z());
  return f + YAML::Dump(spec.base);
}

RunStore::RunStore(const std::string& path, const FalsifySpec& spec, bool fresh)
    : path_(path), spec_(spec) {
  if (fresh) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    std::filesystem::remove(path + "-journal", ec);
  } else if (!std::filesystem::exists(path)) {
    throw InputError(fmt::format("{}: no such file to resume (run once without --resume)", path));
  }
  if (sqlite3_open_v2(
          path.c_str(), &db_,
          SQLITE_OPEN_READWRITE | (fresh ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_FULLMUTEX,
          nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw InputError(fmt::format("{}: cannot open the run database: {}", path, why));
  }
  sqlite3_busy_timeout(db_, 600000);  // other ranks writing: wait up to 10 min for the lock
  const std::string fingerprint = specFingerprint(spec);
  if (fresh) {
    std::string columns;
    for (const auto& d : spec.dims)
      if (d.drawn()) columns += ", " + identifier(d.name) + (d.categorical() ? " TEXT" : " REAL");
    exec("CREATE TABLE IF NOT EXISTS spec (fingerprint TEXT NOT NULL)");
    exec("CREATE TABLE IF NOT EXISTS runs (id INTEGER PRIMARY KEY, phase TEXT NOT NULL" + columns +
         ", robustness REAL, peak_energy_J REAL, status TEXT NOT NULL, failure TEXT, u TEXT NOT "
         "NULL)");
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO spec (fingerprint) VALUES (?)", -1, &st, nullptr);
    sqlite3_bind_text(st, 1, fingerprint.c_str(), -1, SQLITE_TRANSIENT);
    const int rc = sqlite3_step(st);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE)
      throw InputError(fmt::format("{}: cannot write: {}", path, sqlite3_errmsg(db_)));
  } else {
    sqlite3_stmt* st = nullptr;
    std::string stored;
    if (sqlite3_prepare_v2(db_, "SELECT fingerprint FROM spec", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      stored = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    sqlite3_finalize(st);
    if (stored != fingerprint)
      throw InputError(
          fmt::format("{}: holds the runs of another spec, seed or run count; run without --resume "
                      "to start over",
                      path));
  }
  std::string names = "id, phase", marks = "?, ?";
  for (const auto& d : spec.dims)
    if (d.drawn()) {
      names += ", " + identifier(d.name);
      marks += ", ?";
    }
  names += ", robustness, peak_energy_J, status, failure, u";
  marks += ", ?, ?, ?, ?, ?";
  if (sqlite3_prepare_v2(db_, ("INSERT INTO runs (" + names + ") VALUES (" + marks + ")").c_str(),
                         -1, &insert_, nullptr) != SQLITE_OK)
    throw InputError(
        fmt::format("{}: not a run database of this spec: {}", path, sqlite3_errmsg(db_)));
}

RunStore::~RunStore() {
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

void RunStore::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "unknown error";
    sqlite3_free(err);
    throw InputError(fmt::format("{}: {}", path_, why));
  }
}

void RunStore::insert(const RunRecord& rec, const Member& member) {
  std::lock_guard<std::mutex> lock(mutex_);
  sqlite3_reset(insert_);
  sqlite3_clear_bindings(insert_);
  int k = 1;
  sqlite3_bind_int64(insert_, k++, static_cast<sqlite3_int64>(rec.id));
  sqlite3_bind_text(insert_, k++, rec.phase.c_str(), -1, SQLITE_TRANSIENT);
  for (std::size_t i = 0; i < spec_.dims.size(); ++i) {
    const Dimension& d = spec_.dims[i];
    if (!d.drawn()) continue;
    if (d.categorical())
      sqlite3_bind_text(insert_, k++, valueText(d, member.values[i]).c_str(), -1, SQLITE_TRANSIENT);
    else
      sqlite3_bind_double(insert_, k++, member.values[i]);
  }
  const bool ok = rec.status == "ok";
  if (ok) {
    sqlite3_bind_double(insert_, k++, rec.robustness);
    sqlite3_bind_double(insert_, k++, rec.peak_energy_J);
  } else {
    sqlite3_bind_null(insert_, k++);
    sqlite3_bind_null(insert_, k++);
  }
  sqlite3_bind_text(insert_, k++, rec.status.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(insert_, k++, rec.failure.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(insert_, k++, joinU(rec.u).c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(insert_) != SQLITE_DONE)
    throw NumericalError(
        fmt::format("{}: cannot record run {}: {}", path_, rec.id, sqlite3_errmsg(db_)));
}

std::map<std::size_t, RunRecord> RunStore::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::size_t, RunRecord> out;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db_,
                     "SELECT id, phase, robustness, peak_energy_J, status, failure, u FROM runs",
                     -1, &st, nullptr);
  while (sqlite3_step(st) == SQLITE_ROW) {
    RunRecord r;
    r.id = static_cast<std::size_t>(sqlite3_column_int64(st, 0));
    r.phase = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
    r.robustness = sqlite3_column_double(st, 2);
    r.peak_energy_J = sqlite3_column_double(st, 3);
    r.status = reinterpret_cast<const char*>(sqlite3_column_text(st, 4));
    const unsigned char* f = sqlite3_column_text(st, 5);
    r.failure = f ? reinterpret_cast<const char*>(f) : "";
    r.u = splitU(reinterpret_cast<const char*>(sqlite3_column_text(st, 6)));
    out[r.id] = r;
  }
  sqlite3_finalize(st);
  return out;
}

}  // namespace ecpd::falsification
