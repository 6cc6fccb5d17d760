#pragma once
/// 64-bit FNV-1a (Fowler, Noll, Vo): the hash behind airsusp's fingerprints (of a sweep's
/// plan, of a controller's design). Not cryptographic; the same bytes give the same value on
/// every platform.

#include <cstdint>
#include <string_view>

namespace airsusp::io {

class Fnv1a {
 public:
  void add(std::string_view s) {
    for (unsigned char c : s) {
      hash_ ^= c;
      hash_ *= 0x100000001b3ULL;
    }
  }
  /// A field, followed by a separator byte that no text field holds.
  void field(std::string_view s) {
    add(s);
    add(std::string_view("\x1f", 1));
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace airsusp::io
