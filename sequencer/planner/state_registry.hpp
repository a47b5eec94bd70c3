#pragma once
// Interns packed states (bitsets of `words` 64-bit words) and gives each a dense id, so that the
// searches keep per-state data in plain vectors. Open addressing over one flat array of states.

#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace fovea::seq::planner {

class StateRegistry {
 public:
  explicit StateRegistry(int words) : words_(static_cast<size_t>(words)), table_(1024, kEmpty) {}

  // The id of `state` and whether it is new. `state` must not point into the registry.
  std::pair<uint32_t, bool> insert(const uint64_t* state) {
    if (2 * (count_ + 1) > table_.size()) grow();
    size_t mask = table_.size() - 1;
    for (size_t i = hash(state) & mask;; i = (i + 1) & mask) {
      if (table_[i] == kEmpty) {
        auto id = static_cast<uint32_t>(count_++);
        data_.insert(data_.end(), state, state + words_);
        table_[i] = id;
        return {id, true};
      }
      if (std::memcmp(get(table_[i]), state, words_ * sizeof(uint64_t)) == 0) return {table_[i], false};
    }
  }
  const uint64_t* get(uint32_t id) const { return data_.data() + static_cast<size_t>(id) * words_; }
  size_t size() const { return count_; }

 private:
  static constexpr uint32_t kEmpty = UINT32_MAX;

  size_t hash(const uint64_t* s) const {
    uint64_t h = 0x9e3779b97f4a7c15u;
    for (size_t w = 0; w < words_; ++w) {
      h ^= s[w] + 0x9e3779b97f4a7c15u + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdu;
      h ^= h >> 33;
    }
    return static_cast<size_t>(h);
  }

  void grow() {
    std::vector<uint32_t> bigger(table_.size() * 2, kEmpty);
    size_t mask = bigger.size() - 1;
    for (uint32_t id = 0; id < count_; ++id) {
      size_t i = hash(get(id)) & mask;
      while (bigger[i] != kEmpty) i = (i + 1) & mask;
      bigger[i] = id;
    }
    table_.swap(bigger);
  }

  size_t words_;
  std::vector<uint64_t> data_;
  std::vector<uint32_t> table_;
  size_t count_ = 0;
};

}  // namespace fovea::seq::planner
