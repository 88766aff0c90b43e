// SHA-256 of a byte string (private to db/): records which file an import came from.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace rig::db {

// Lowercase hex, as printed by sha256sum.
std::string sha256_hex(std::string_view bytes);

// The same digest of bytes given piece by piece (rig push hashes a session without a copy).
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(std::string_view bytes);
  std::string hex();  // once, at the end

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

}  // namespace rig::db
