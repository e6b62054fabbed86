// Content hashes (XXH3-64, Debian's libxxhash) that key the reference store and appear in
// every result: of bytes, of files, and of a loaded scene's content.
#pragma once

#include <xxhash.h>

#include <filesystem>
#include <string>
#include <string_view>

#include "common/scene.h"

namespace gibench {

// Streaming XXH3-64; `hex()` is 16 lowercase hex digits.
class ContentHasher {
 public:
  ContentHasher();
  ~ContentHasher();
  ContentHasher(const ContentHasher&) = delete;
  ContentHasher& operator=(const ContentHasher&) = delete;

  void add_bytes(const void* data, size_t size);
  void add(std::string_view text);  // length-prefixed, so "ab"+"c" differs from "a"+"bc"
  void add(double value);
  void add(uint64_t value);
  void add(const vec3& v);
  std::string hex() const;

 private:
  XXH3_state_t* state_;
};

std::string hash_bytes(std::string_view bytes);
// The hash of a file's bytes; throws std::runtime_error when it cannot be read.
std::string hash_file(const std::filesystem::path& file);

// The hash of everything in a loaded scene that can change an image: camera, materials,
// geometry (OBJ contents included, after loading), emission, lights, background, and the
// reference algorithm — but not the name, the description or the file's formatting.
std::string scene_content_hash(const Scene& scene);

}  // namespace gibench
