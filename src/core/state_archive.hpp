// StateWriter and StateReader: the binary form of a simulation's dynamic state, for
// checkpoints and the C API's in-memory state (dustwake/state.hpp).
//
// Each stateful class has one member template, `template <class A> void transfer_state(A& a)`,
// that names its fields in order: a(x, y, ...). With a StateWriter the call appends them, with
// a StateReader it reads them back into the same fields. One function for both directions
// keeps saving and loading from drifting apart. Numbers are stored as the bytes of this
// build (native byte order and sizes; the header of a state records them), so a restored
// double is the saved double, bit for bit.
//
// A reader checks every length against the bytes left before allocating, so a damaged
// buffer gives a StateError naming the byte offset, never a crash or a huge allocation.
// seal() and unseal() wrap a whole state in a tag, a format version and a CRC-32C of the
// payload, so that damage a length check cannot see (a flipped bit in a number) is refused.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <cstring>
#include <deque>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "dustwake/state.hpp"
#include "core/crc32c.hpp"

namespace dustwake::core {

class StateWriter {
 public:
  static constexpr bool saving = true;

  template <class... T>
  void operator()(const T&... values) {
    (put(values), ...);
  }
  /// Appends a 4-character section tag; the reader checks it (a misplaced field is caught at
  /// the next section, with the section's name).
  void tag(const char (&name)[5]) { bytes_.append(name, 4); }
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  template <class T>
  void put(const T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
    } else {
      const_cast<T&>(v).transfer_state(*this);  // transfer_state only reads when saving
    }
  }
  void put(bool b) { put(std::uint8_t(b ? 1 : 0)); }
  void put(const Eigen::Vector3d& v) { (*this)(v.x(), v.y(), v.z()); }
  void put(const std::string& s) {
    put(std::uint64_t(s.size()));
    bytes_.append(s);
  }
  template <class T, std::size_t N>
  void put(const std::array<T, N>& a) {
    for (const T& v : a) put(v);
  }
  template <class T>
  void put(const std::optional<T>& o) {
    put(std::uint8_t(o.has_value()));
    if (o) put(*o);
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(std::uint64_t(v.size()));
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    } else {
      for (const T& e : v) put(e);
    }
  }
  template <class T>
  void put(const std::deque<T>& d) {
    put(std::uint64_t(d.size()));
    for (const T& e : d) put(e);
  }

  std::string bytes_;
};

class StateReader {
 public:
  static constexpr bool saving = false;

  /// Reads from [data, data + size); `what` names the buffer in messages.
  StateReader(const char* data, std::size_t size, std::string what)
      : data_(data), size_(size), what_(std::move(what)) {}

  template <class... T>
  void operator()(T&... values) {
    (get(values), ...);
  }
  void tag(const char (&name)[5]) {
    need(4, name);
    if (std::memcmp(data_ + at_, name, 4) != 0)
      fail(std::string("section '") + name + "' expected (another build or another case?)");
    at_ += 4;
  }
  /// Throws unless every byte was read.
  void finish() const {
    if (at_ != size_) fail(std::to_string(size_ - at_) + " bytes are left over after the state");
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw StateError(what_ + ": " + why + " (at byte " + std::to_string(at_) + " of " +
                     std::to_string(size_) + ")");
  }
  void need(std::size_t n, const char* item) const {
    if (n > size_ - at_) fail(std::string("truncated in ") + item);
  }
  template <class T>
  void get(T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      need(sizeof(T), "a number");
      std::memcpy(&v, data_ + at_, sizeof(T));
      at_ += sizeof(T);
    } else {
      v.transfer_state(*this);
    }
  }
  void get(bool& b) {  // a byte other than 0 or 1 would be undefined as a bool
    std::uint8_t v = 0;
    get(v);
    if (v > 1) fail("a damaged flag");
    b = v == 1;
  }
  void get(Eigen::Vector3d& v) { (*this)(v.x(), v.y(), v.z()); }
  void get(std::string& s) {
    const std::size_t n = length(1, "a string");
    s.assign(data_ + at_, n);
    at_ += n;
  }
  template <class T, std::size_t N>
  void get(std::array<T, N>& a) {
    for (T& v : a) get(v);
  }
  template <class T>
  void get(std::optional<T>& o) {
    std::uint8_t has = 0;
    get(has);
    if (has > 1) fail("a damaged optional flag");
    if (!has) {
      o.reset();
      return;
    }
    o.emplace();
    get(*o);
  }
  template <class T>
  void get(std::vector<T>& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      const std::size_t n = length(sizeof(T), "an array");
      v.resize(n);
      if (n > 0) std::memcpy(v.data(), data_ + at_, n * sizeof(T));  // data() may be null at 0
      at_ += n * sizeof(T);
    } else {
      const std::size_t n = length(1, "a list");  // every element takes a byte at least
      v.resize(n);
      for (T& e : v) get(e);
    }
  }
  template <class T>
  void get(std::deque<T>& d) {
    const std::size_t n = length(1, "a list");
    d.resize(n);
    for (T& e : d) get(e);
  }
  // A stored element count, checked against the bytes left (each element >= `bytes_each`).
  std::size_t length(std::size_t bytes_each, const char* item) {
    std::uint64_t n = 0;
    get(n);
    if (n > (size_ - at_) / bytes_each) fail(std::string("truncated, or a damaged length of ") + item);
    return static_cast<std::size_t>(n);
  }

  const char* data_;
  std::size_t size_, at_ = 0;
  std::string what_;
};

/// Loads `bytes` into `object` (anything with transfer_state) all or nothing: if they turn
/// out damaged, `before` (the object's own state, saved first) is loaded back and the
/// StateError goes on. `what` names the bytes in messages.
template <class Object>
void load_all_or_nothing(Object& object, const std::string& bytes, const std::string& before,
                         const std::string& what) {
  try {
    StateReader r(bytes.data(), bytes.size(), what);
    object.transfer_state(r);
    r.finish();
  } catch (...) {
    StateReader back(before.data(), before.size(), what);
    object.transfer_state(back);
    throw;
  }
}

/// Wraps `payload` for keeping: `tag`, the format version, the CRC-32C of the payload and the
/// payload with its length.
inline std::string seal(const char (&tag)[5], std::uint32_t format, const std::string& payload) {
  StateWriter w;
  w.tag(tag);
  w(format, crc32c(payload.data(), payload.size()), payload);
  return w.take();
}

/// The payload of seal()ed bytes after checking, in this order, the tag, the format version,
/// the length and the checksum. Throws StateError, its message starting with `what`.
inline std::string unseal(const char* data, std::size_t size, const char (&tag)[5],
                          std::uint32_t format, const std::string& what) {
  StateReader r(data, size, what);
  r.tag(tag);
  std::uint32_t stored_format = 0, stored_crc = 0;
  r(stored_format);
  if (stored_format != format)
    throw StateError(what + ": format " + std::to_string(stored_format) + ", this build reads format " +
                     std::to_string(format) + " (written by another version, or damaged)");
  std::string payload;
  r(stored_crc, payload);
  r.finish();
  if (crc32c(payload.data(), payload.size()) != stored_crc)
    throw StateError(what + ": damaged: its checksum (CRC-32C) does not match its contents");
  return payload;
}

}  // namespace dustwake::core
