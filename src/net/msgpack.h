// MessagePack (github.com/msgpack/msgpack/blob/master/spec.md), the encoding of NanoVer's
// messages: the values they carry (nil, booleans, integers, floats, strings, binary, arrays and
// maps with string keys), encoded in the smallest form and decoded with limits, so that a
// client's malformed or hostile message is a DecodeError naming the byte where it went wrong.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace tsg::msgpack {

struct DecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Value;
using Array = std::vector<Value>;
using Map = std::vector<std::pair<std::string, Value>>;  // in order; keys are strings
using Bytes = std::vector<std::uint8_t>;

struct Value {
  std::variant<std::monostate, bool, std::int64_t, double, std::string, Bytes, Array, Map> v;

  Value() = default;
  Value(std::nullptr_t) {}
  Value(bool b) : v(b) {}
  Value(int i) : v(std::int64_t(i)) {}
  Value(std::int64_t i) : v(i) {}
  Value(std::uint64_t i) : v(std::int64_t(i)) {}  // values past 2^63 are not sent
  Value(double d) : v(d) {}
  Value(const char* s) : v(std::string(s)) {}
  Value(std::string s) : v(std::move(s)) {}
  Value(Bytes b) : v(std::move(b)) {}
  Value(Array a) : v(std::move(a)) {}
  Value(Map m) : v(std::move(m)) {}

  bool is_nil() const { return std::holds_alternative<std::monostate>(v); }
  bool is_map() const { return std::holds_alternative<Map>(v); }
  bool is_array() const { return std::holds_alternative<Array>(v); }
  bool is_string() const { return std::holds_alternative<std::string>(v); }
  bool is_number() const {
    return std::holds_alternative<std::int64_t>(v) || std::holds_alternative<double>(v);
  }
  // The value as that type; std::invalid_argument naming what it is otherwise.
  bool as_bool() const;
  std::int64_t as_int() const;  // an integer (or a float with an integral value)
  double as_double() const;     // an integer or a float
  const std::string& as_string() const;
  const Bytes& as_bytes() const;
  const Array& as_array() const;
  const Map& as_map() const;
  Map& as_map();
  // A map's value at `key`, or null when absent (and when this is not a map).
  const Value* find(std::string_view key) const;
  const char* type_name() const;  // "nil", "bool", "int", "float", "str", "bin", "array", "map"
};

bool operator==(const Value& a, const Value& b);

Bytes encode(const Value& value);
void encode(const Value& value, Bytes& out);  // appended
// One whole value filling `data`; maps and arrays at most `max_depth` deep, at most
// `max_elements` elements and map entries in all (each claimed length is checked against the
// bytes left before anything is allocated).
Value decode(const std::uint8_t* data, std::size_t size, std::size_t max_depth = 32,
             std::size_t max_elements = 1u << 22);

// Little-endian float32 and uint32 arrays as binary (NanoVer's typed arrays) and back.
Bytes float32_bytes(const std::vector<float>& values);
Bytes uint32_bytes(const std::vector<std::uint32_t>& values);
std::vector<float> float32_values(const Bytes& bytes);  // DecodeError unless a multiple of 4

}  // namespace tsg::msgpack
