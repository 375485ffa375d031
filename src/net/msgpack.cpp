#include "net/msgpack.h"

#include <bit>
#include <cstring>

namespace tsg::msgpack {
namespace {

static_assert(std::endian::native == std::endian::little, "the byte order below assumes it");

void put(Bytes& out, std::uint8_t b) { out.push_back(b); }
template <class T>
void put_be(Bytes& out, T v) {  // big endian, as MessagePack wants
  for (int i = int(sizeof(T)) - 1; i >= 0; --i)
    out.push_back(std::uint8_t(std::uint64_t(v) >> (8 * i)));
}

void put_length(Bytes& out, std::size_t n, std::uint8_t fix, std::size_t fix_max, std::uint8_t m8,
                std::uint8_t m16, std::uint8_t m32) {
  if (fix && n <= fix_max)
    put(out, std::uint8_t(fix | n));
  else if (m8 && n <= 0xff)
    put(out, m8), put(out, std::uint8_t(n));
  else if (n <= 0xffff)
    put(out, m16), put_be(out, std::uint16_t(n));
  else
    put(out, m32), put_be(out, std::uint32_t(n));
}

void put_int(Bytes& out, std::int64_t i) {
  if (i >= 0) {
    if (i < 128) return put(out, std::uint8_t(i));
    if (i <= 0xff) return put(out, 0xcc), put(out, std::uint8_t(i));
    if (i <= 0xffff) return put(out, 0xcd), put_be(out, std::uint16_t(i));
    if (i <= 0xffffffffLL) return put(out, 0xce), put_be(out, std::uint32_t(i));
    return put(out, 0xcf), put_be(out, std::uint64_t(i));
  }
  if (i >= -32) return put(out, std::uint8_t(std::int8_t(i)));
  if (i >= -128) return put(out, 0xd0), put(out, std::uint8_t(std::int8_t(i)));
  if (i >= -32768) return put(out, 0xd1), put_be(out, std::uint16_t(std::int16_t(i)));
  if (i >= -2147483648LL) return put(out, 0xd2), put_be(out, std::uint32_t(std::int32_t(i)));
  put(out, 0xd3), put_be(out, std::uint64_t(i));
}

class Reader {
 public:
  Reader(const std::uint8_t* d, std::size_t n, std::size_t depth, std::size_t elements)
      : d_(d), n_(n), depth_(depth), elements_(elements) {}
  Value value(std::size_t depth);
  std::size_t at() const { return i_; }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw DecodeError("MessagePack: " + what + " at byte " + std::to_string(i_));
  }
  void need(std::size_t k) const {
    if (n_ - i_ < k)
      fail("truncated (" + std::to_string(k) + " bytes wanted, " + std::to_string(n_ - i_) +
           " left)");
  }
  std::uint64_t be(std::size_t k) {
    need(k);
    std::uint64_t v = 0;
    for (std::size_t j = 0; j < k; ++j) v = (v << 8) | d_[i_ + j];
    i_ += k;
    return v;
  }
  std::string str(std::size_t len) {
    need(len);
    std::string s(reinterpret_cast<const char*>(d_ + i_), len);
    i_ += len;
    return s;
  }
  Bytes bin(std::size_t len) {
    need(len);
    Bytes b(d_ + i_, d_ + i_ + len);
    i_ += len;
    return b;
  }
  void count(std::size_t k) {
    // Every element takes a byte at least: a length beyond the bytes left is a lie.
    if (k > n_ - i_)
      fail("a length of " + std::to_string(k) + " with " + std::to_string(n_ - i_) + " bytes left");
    if (k > elements_) fail("more than the limit of elements");
    elements_ -= k;
  }
  Value array(std::size_t len, std::size_t depth) {
    count(len);
    Array a;
    a.reserve(len);
    for (std::size_t j = 0; j < len; ++j) a.push_back(value(depth + 1));
    return a;
  }
  Value map(std::size_t len, std::size_t depth) {
    count(len);
    Map m;
    m.reserve(len);
    for (std::size_t j = 0; j < len; ++j) {
      Value key = value(depth + 1);
      if (!key.is_string())
        fail(std::string("a map key that is ") + key.type_name() + ", not a string");
      m.emplace_back(std::move(std::get<std::string>(key.v)), value(depth + 1));
    }
    return m;
  }

  const std::uint8_t* d_;
  std::size_t n_, i_ = 0, depth_, elements_;
};

Value Reader::value(std::size_t depth) {
  if (depth > depth_) fail("nested deeper than " + std::to_string(depth_));
  need(1);
  const std::uint8_t t = d_[i_++];
  if (t <= 0x7f) return std::int64_t(t);
  if (t >= 0xe0) return std::int64_t(std::int8_t(t));
  if ((t & 0xe0) == 0xa0) return str(t & 0x1f);
  if ((t & 0xf0) == 0x90) return array(t & 0x0f, depth);
  if ((t & 0xf0) == 0x80) return map(t & 0x0f, depth);
  switch (t) {
    case 0xc0: return nullptr;
    case 0xc2: return false;
    case 0xc3: return true;
    case 0xc4: return bin(be(1));
    case 0xc5: return bin(be(2));
    case 0xc6: return bin(be(4));
    case 0xca: {
      const auto bits = std::uint32_t(be(4));
      float f;
      std::memcpy(&f, &bits, 4);
      return double(f);
    }
    case 0xcb: {
      const std::uint64_t bits = be(8);
      double f;
      std::memcpy(&f, &bits, 8);
      return f;
    }
    case 0xcc: return std::int64_t(be(1));
    case 0xcd: return std::int64_t(be(2));
    case 0xce: return std::int64_t(be(4));
    case 0xcf: {
      const std::uint64_t u = be(8);
      if (u > std::uint64_t(INT64_MAX)) fail("an unsigned integer past 2^63");
      return std::int64_t(u);
    }
    case 0xd0: return std::int64_t(std::int8_t(be(1)));
    case 0xd1: return std::int64_t(std::int16_t(be(2)));
    case 0xd2: return std::int64_t(std::int32_t(be(4)));
    case 0xd3: return std::int64_t(be(8));
    case 0xd9: return str(be(1));
    case 0xda: return str(be(2));
    case 0xdb: return str(be(4));
    case 0xdc: return array(be(2), depth);
    case 0xdd: return array(be(4), depth);
    case 0xde: return map(be(2), depth);
    case 0xdf: return map(be(4), depth);
    default: break;
  }
  --i_;
  fail("type byte 0x" + [t] {
    const char* hex = "0123456789abcdef";
    return std::string{hex[t >> 4], hex[t & 15]};
  }() + " (an extension or reserved type), which NanoVer's messages do not use");
}

[[noreturn]] void wrong(const Value& v, const char* wanted) {
  throw std::invalid_argument(std::string("expected ") + wanted + ", got " + v.type_name());
}

}  // namespace

const char* Value::type_name() const {
  static const char* names[] = {"nil", "bool", "int", "float", "str", "bin", "array", "map"};
  return names[v.index()];
}
bool Value::as_bool() const {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  wrong(*this, "a boolean");
}
std::int64_t Value::as_int() const {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v); d && *d == double(std::int64_t(*d)))
    return std::int64_t(*d);
  wrong(*this, "an integer");
}
double Value::as_double() const {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return double(*i);
  wrong(*this, "a number");
}
const std::string& Value::as_string() const {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  wrong(*this, "a string");
}
const Bytes& Value::as_bytes() const {
  if (const auto* b = std::get_if<Bytes>(&v)) return *b;
  wrong(*this, "binary");
}
const Array& Value::as_array() const {
  if (const auto* a = std::get_if<Array>(&v)) return *a;
  wrong(*this, "an array");
}
const Map& Value::as_map() const {
  if (const auto* m = std::get_if<Map>(&v)) return *m;
  wrong(*this, "a map");
}
Map& Value::as_map() {
  if (auto* m = std::get_if<Map>(&v)) return *m;
  wrong(*this, "a map");
}
const Value* Value::find(std::string_view key) const {
  const auto* m = std::get_if<Map>(&v);
  if (!m) return nullptr;
  for (const auto& [k, value] : *m)
    if (k == key) return &value;
  return nullptr;
}

bool operator==(const Value& a, const Value& b) { return a.v == b.v; }

void encode(const Value& value, Bytes& out) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          put(out, 0xc0);
        } else if constexpr (std::is_same_v<T, bool>) {
          put(out, x ? 0xc3 : 0xc2);
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          put_int(out, x);
        } else if constexpr (std::is_same_v<T, double>) {
          std::uint64_t bits;
          std::memcpy(&bits, &x, 8);
          put(out, 0xcb), put_be(out, bits);
        } else if constexpr (std::is_same_v<T, std::string>) {
          put_length(out, x.size(), 0xa0, 31, 0xd9, 0xda, 0xdb);
          out.insert(out.end(), x.begin(), x.end());
        } else if constexpr (std::is_same_v<T, Bytes>) {
          put_length(out, x.size(), 0, 0, 0xc4, 0xc5, 0xc6);
          out.insert(out.end(), x.begin(), x.end());
        } else if constexpr (std::is_same_v<T, Array>) {
          put_length(out, x.size(), 0x90, 15, 0, 0xdc, 0xdd);
          for (const Value& e : x) encode(e, out);
        } else {
          put_length(out, x.size(), 0x80, 15, 0, 0xde, 0xdf);
          for (const auto& [k, e] : x) {
            encode(Value(k), out);
            encode(e, out);
          }
        }
      },
      value.v);
}

Bytes encode(const Value& value) {
  Bytes out;
  encode(value, out);
  return out;
}

Value decode(const std::uint8_t* data, std::size_t size, std::size_t max_depth,
             std::size_t max_elements) {
  Reader r(data, size, max_depth, max_elements);
  Value v = r.value(0);
  if (r.at() != size)
    throw DecodeError("MessagePack: " + std::to_string(size - r.at()) +
                      " bytes after the value, at byte " + std::to_string(r.at()));
  return v;
}

Bytes float32_bytes(const std::vector<float>& values) {
  Bytes b(values.size() * 4);
  if (!values.empty()) std::memcpy(b.data(), values.data(), b.size());
  return b;
}
Bytes uint32_bytes(const std::vector<std::uint32_t>& values) {
  Bytes b(values.size() * 4);
  if (!values.empty()) std::memcpy(b.data(), values.data(), b.size());
  return b;
}
std::vector<float> float32_values(const Bytes& bytes) {
  if (bytes.size() % 4)
    throw DecodeError("float32 array of " + std::to_string(bytes.size()) + " bytes");
  std::vector<float> v(bytes.size() / 4);
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), bytes.size());
  return v;
}

}  // namespace tsg::msgpack
