#include "model/model_cache.h"

#include <cstring>
#include <list>
#include <mutex>
#include <utility>

#include "common/input_file.h"
#include "model/armature.h"

namespace ecpd::model {
namespace {

// The most recently used entries, by key, up to a capacity: a campaign names a few models; a
// falsification run that draws mass_scale makes a new plant per run, which must not pile up.
template <class T>
class SharedCache {
 public:
  template <class Build>
  std::shared_ptr<const T> get(const std::string& key, Build build) {
    if (auto found = find(key)) return found;
    // Built outside the lock, so that threads building different models overlap; a thread
    // that built the same key meanwhile wins, and the copy built here is dropped (the two are
    // equal: the same inputs).
    std::shared_ptr<const T> made = build();
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& e : entries_)
      if (e.first == key) return e.second;
    ++built_;
    entries_.emplace_front(key, made);
    if (entries_.size() > kCapacity) entries_.pop_back();
    return made;
  }
  long built() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return built_;
  }

 private:
  static constexpr std::size_t kCapacity = 32;
  std::shared_ptr<const T> find(const std::string& key) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);  // most recently used first
        return entries_.front().second;
      }
    return nullptr;
  }
  mutable std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const T>>> entries_;
  long built_ = 0;
};

SharedCache<Chain>& chains() {
  static SharedCache<Chain> cache;
  return cache;
}

SharedCache<RobotModel>& models() {
  static SharedCache<RobotModel> cache;
  return cache;
}

// Keys are the inputs themselves, with numbers as their bytes (so −0 and 0, or two NaNs with
// different payloads, stay apart) and fields separated by a NUL.
void appendBytes(std::string& key, const void* data, std::size_t size) {
  key.append(static_cast<const char*>(data), size);
  key.push_back('\0');
}

void appendText(std::string& key, const std::string& text) {
  appendBytes(key, text.data(), text.size());
}

std::string chainKey(const std::string& urdf_path, const std::string& urdf_text,
                     const ChainOptions& options) {
  std::string key;
  appendText(key, urdf_path);  // the path is in the chain's messages (Chain::source)
  appendText(key, urdf_text);
  appendText(key, options.base);
  appendText(key, options.tip);
  appendBytes(key, options.gravity.data(), sizeof(double) * 3);
  appendBytes(key, &options.repair_inertia, sizeof options.repair_inertia);
  return key;
}

std::shared_ptr<const Chain> chainOf(const std::string& urdf_path, const std::string& text,
                                     const ChainOptions& options) {
  return chains().get(chainKey(urdf_path, text, options), [&] {
    return std::make_shared<const Chain>(parseUrdfChain(text, urdf_path, options));
  });
}

}  // namespace

std::shared_ptr<const Chain> sharedChain(const std::string& urdf_path,
                                         const ChainOptions& options) {
  return chainOf(urdf_path, readInputFile(urdf_path, "URDF file", kMaxUrdfBytes), options);
}

std::shared_ptr<const RobotModel> sharedModel(const std::string& urdf_path,
                                              const ChainOptions& options,
                                              const ModelVariant& variant,
                                              const std::string& field) {
  const std::string text = readInputFile(urdf_path, "URDF file", kMaxUrdfBytes);
  std::string key = chainKey(urdf_path, text, options);
  appendBytes(key, variant.armature.data(), sizeof(double) * variant.armature.size());
  appendBytes(key, &variant.mass_scale, sizeof variant.mass_scale);
  return models().get(key, [&] {
    Chain chain = *chainOf(urdf_path, text, options);
    if (variant.armature.size() > 0) setArmature(chain, variant.armature, field);
    if (variant.mass_scale != 1.0)
      for (auto& b : chain.bodies) {
        b.mass.mass *= variant.mass_scale;
        b.mass.inertia_about_com *= variant.mass_scale;
      }
    return std::make_shared<const RobotModel>(std::move(chain));
  });
}

ModelCacheStatistics modelCacheStatistics() { return {chains().built(), models().built()}; }

}  // namespace ecpd::model
