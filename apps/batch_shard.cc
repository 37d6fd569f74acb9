#include "apps/batch_shard.h"

#include <cctype>

#include "common/input_error.h"

namespace apps {
namespace {

// A non-negative decimal integer below 10^9, or -1.
long Count(const std::string& s) {
  if (s.empty() || s.size() > 9) return -1;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
  }
  return std::stol(s);
}

}  // namespace

std::string BatchShard::Text() const {
  return count == 1 ? std::string() : std::to_string(index) + "/" + std::to_string(count);
}

BatchShard ParseShard(const std::string& text) {
  if (text.empty()) return {};
  const size_t slash = text.find('/');
  const long i = slash == std::string::npos ? -1 : Count(text.substr(0, slash));
  const long n = slash == std::string::npos ? -1 : Count(text.substr(slash + 1));
  if (i < 0 || n < 0) {
    throw common::InputError("--shard", "expected i/n with whole numbers 0 <= i < n, got '" +
                                            text + "'");
  }
  if (n < 1) throw common::InputError("--shard", "n must be at least 1, got '" + text + "'");
  if (i >= n) {
    throw common::InputError("--shard", "i must be in 0.." + std::to_string(n - 1) + ", got '" +
                                            text + "'");
  }
  return BatchShard{static_cast<int>(i), static_cast<int>(n)};
}

}  // namespace apps
