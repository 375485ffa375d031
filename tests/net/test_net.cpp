// The network layer's pieces against their specifications: MessagePack encodings byte for byte
// (spec examples), decoding that refuses what is malformed or hostile; SHA-1 (FIPS 180 test
// vectors), the WebSocket handshake (RFC 6455's example) and frames; NanoVer's frames from a
// state and its interactions as traps against the force formula of its server.
#include <gtest/gtest.h>

#include <cmath>

#include "model/chain_swarm.h"
#include "net/msgpack.h"
#include "net/nanover.h"
#include "net/websocket.h"

namespace tsg::test {
namespace {

using msgpack::Bytes;
using msgpack::Value;

std::string hex(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    const char* d = "0123456789abcdef";
    out += d[c >> 4];
    out += d[c & 15];
  }
  return out;
}

Bytes bytes(std::initializer_list<int> b) {
  Bytes out;
  for (int x : b) out.push_back(std::uint8_t(x));
  return out;
}

TEST(MessagePack, EncodesInTheSmallestForms) {
  EXPECT_EQ(msgpack::encode(Value(nullptr)), bytes({0xc0}));
  EXPECT_EQ(msgpack::encode(Value(true)), bytes({0xc3}));
  EXPECT_EQ(msgpack::encode(Value(5)), bytes({0x05}));
  EXPECT_EQ(msgpack::encode(Value(-3)), bytes({0xfd}));
  EXPECT_EQ(msgpack::encode(Value(200)), bytes({0xcc, 200}));
  EXPECT_EQ(msgpack::encode(Value(-200)), bytes({0xd1, 0xff, 0x38}));
  EXPECT_EQ(msgpack::encode(Value(70000)), bytes({0xce, 0x00, 0x01, 0x11, 0x70}));
  EXPECT_EQ(msgpack::encode(Value(1.5)), bytes({0xcb, 0x3f, 0xf8, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(msgpack::encode(Value("a")), bytes({0xa1, 'a'}));
  EXPECT_EQ(msgpack::encode(Value(Bytes{1, 2})), bytes({0xc4, 2, 1, 2}));
  EXPECT_EQ(msgpack::encode(Value(msgpack::Map{{"a", 1}})), bytes({0x81, 0xa1, 'a', 0x01}));
  EXPECT_EQ(msgpack::encode(Value(msgpack::Array{1, "b"})), bytes({0x92, 0x01, 0xa1, 'b'}));
  // 40 characters: str8; 300 elements: array16.
  EXPECT_EQ(msgpack::encode(Value(std::string(40, 'x')))[0], 0xd9);
  const Bytes a = msgpack::encode(Value(msgpack::Array(300, Value(0))));
  EXPECT_EQ(Bytes(a.begin(), a.begin() + 3), bytes({0xdc, 0x01, 0x2c}));
}

TEST(MessagePack, DecodesWhatItEncodesAndTheOtherForms) {
  const Value v = msgpack::Map{
      {"frame", msgpack::Map{{"frame.index", 0},
                             {"particle.positions", msgpack::float32_bytes({1.f, -2.f, 3.5f})},
                             {"names", msgpack::Array{"C1", "O1"}},
                             {"t", 0.25},
                             {"big", std::int64_t(1) << 40},
                             {"neg", std::int64_t(-1) << 40},
                             {"nil", nullptr},
                             {"yes", false}}}};
  const Bytes b = msgpack::encode(v);
  EXPECT_EQ(msgpack::decode(b.data(), b.size()), v);
  // float32 (Unity's) reads as a double; uint64 and int8 forms; str16; map16.
  const Bytes f32 = bytes({0xca, 0x3f, 0xc0, 0x00, 0x00});
  EXPECT_EQ(msgpack::decode(f32.data(), f32.size()).as_double(), 1.5);
  const Bytes u64 = bytes({0xcf, 0, 0, 0, 1, 0, 0, 0, 0});
  EXPECT_EQ(msgpack::decode(u64.data(), u64.size()).as_int(), std::int64_t(1) << 32);
  const Bytes i8 = bytes({0xd0, 0x80});
  EXPECT_EQ(msgpack::decode(i8.data(), i8.size()).as_int(), -128);
  EXPECT_EQ(msgpack::float32_values(v.find("frame")->find("particle.positions")->as_bytes()),
            (std::vector<float>{1.f, -2.f, 3.5f}));
}

TEST(MessagePack, RefusesTheMalformedAndTheHostileNamingTheByte) {
  const auto refuses = [](const Bytes& b, const std::string& what) {
    try {
      msgpack::decode(b.data(), b.size(), 8);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const msgpack::DecodeError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refuses({}, "truncated");
  refuses(bytes({0xa3, 'a'}), "truncated");                     // a string cut short
  refuses(bytes({0x81, 0x01, 0x02}), "a map key that is int");  // NanoVer's keys are strings
  refuses(bytes({0x01, 0x02}), "1 bytes after the value");
  refuses(bytes({0xc7, 0x01, 0x05, 0x00}), "extension");
  // An array claiming four billion elements in five bytes: refused before allocating.
  refuses(bytes({0xdd, 0xff, 0xff, 0xff, 0xff}), "a length of 4294967295 with 0 bytes left");
  // Nested past the limit (8 here).
  refuses(Bytes(12, 0x91), "nested deeper than 8");
  refuses(bytes({0xcf, 0xff, 0, 0, 0, 0, 0, 0, 0}), "past 2^63");
  EXPECT_THROW(Value(1).as_string(), std::invalid_argument);
  EXPECT_THROW(msgpack::float32_values(Bytes(5)), msgpack::DecodeError);
}

TEST(WebSocket, Sha1Base64AndTheHandshakeOfRfc6455) {
  EXPECT_EQ(hex(ws::sha1("abc")), "a9993e364706816aba3e25717850c26c9cd0d89d");
  EXPECT_EQ(hex(ws::sha1("")), "da39a3ee5e6b4b0d3255bfef95601890afd80709");
  EXPECT_EQ(hex(ws::sha1("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "84983e441c3bd26ebaae4aa1f95129e5e54670f1");
  EXPECT_EQ(ws::base64("any carnal pleas"), "YW55IGNhcm5hbCBwbGVhcw==");
  EXPECT_EQ(ws::base64("any carnal pleasu"), "YW55IGNhcm5hbCBwbGVhc3U=");
  EXPECT_EQ(ws::accept_key("dGhlIHNhbXBsZSBub25jZQ=="), "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");

  std::string in =
      "GET /chat?token=abc HTTP/1.1\r\nHost: server.example.com\r\nUpgrade: websocket\r\n"
      "Connection: keep-alive, Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
      "Sec-WebSocket-Version: 13\r\n\r\nrest";
  const auto r = ws::read_http_request(in);
  ASSERT_TRUE(r);
  EXPECT_EQ(in, "rest");  // the bytes after the head stay
  EXPECT_EQ(r->target, "/chat?token=abc");
  EXPECT_TRUE(r->wants_websocket());
  EXPECT_NE(ws::handshake_response(*r).find("Sec-WebSocket-Accept: s3pPLMBiTxaQ9kYGzzhZRbK+xOo="),
            std::string::npos);
  std::string partial = "GET / HTTP/1.1\r\nHost: x\r\n";
  EXPECT_FALSE(ws::read_http_request(partial));  // not whole yet
  std::string huge(10000, 'a');
  EXPECT_THROW(ws::read_http_request(huge), ws::ProtocolError);
  std::string junk = "hello\r\n\r\n";
  EXPECT_THROW(ws::read_http_request(junk), ws::ProtocolError);
}

// A client frame: masked with `mask`.
Bytes client_frame(int first_byte, const std::string& payload, Bytes mask = bytes({1, 2, 3, 4})) {
  Bytes f{std::uint8_t(first_byte)};
  if (payload.size() < 126) {
    f.push_back(std::uint8_t(0x80 | payload.size()));
  } else {
    f.push_back(0x80 | 126);
    f.push_back(std::uint8_t(payload.size() >> 8));
    f.push_back(std::uint8_t(payload.size()));
  }
  f.insert(f.end(), mask.begin(), mask.end());
  for (std::size_t i = 0; i < payload.size(); ++i)
    f.push_back(std::uint8_t(payload[i]) ^ mask[i & 3]);
  return f;
}

TEST(WebSocket, FramesUnmaskJoinFragmentsAndKeepTheirLimits) {
  ws::FrameReader reader(1000);
  // A message in two fragments with a ping between them, fed a byte at a time.
  Bytes stream = client_frame(0x02, "hel");
  const Bytes ping = client_frame(0x89, "p"), last = client_frame(0x80, std::string(200, 'o'));
  stream.insert(stream.end(), ping.begin(), ping.end());
  stream.insert(stream.end(), last.begin(), last.end());
  std::vector<ws::Message> got;
  for (std::uint8_t b : stream)
    for (ws::Message& m : reader.feed(&b, 1)) got.push_back(std::move(m));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].opcode, ws::Opcode::ping);
  EXPECT_EQ(got[1].opcode, ws::Opcode::binary);
  EXPECT_EQ(std::string(got[1].payload.begin(), got[1].payload.end()),
            "hel" + std::string(200, 'o'));
  // Server frames: unmasked, with the 16-bit length past 125 bytes.
  const auto f = ws::frame(ws::Opcode::binary, got[1].payload.data(), got[1].payload.size());
  EXPECT_EQ(Bytes(f.begin(), f.begin() + 4), bytes({0x82, 126, 0, 203}));

  const auto refuses = [](Bytes frame, const std::string& what, std::size_t limit = 1000) {
    ws::FrameReader r(limit);
    try {
      r.feed(frame.data(), frame.size());
      ADD_FAILURE() << "accepted: " << what;
    } catch (const ws::ProtocolError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refuses(bytes({0x82, 0x03, 'a', 'b', 'c'}), "unmasked");
  refuses(client_frame(0x82, std::string(300, 'x')), "more than 100 bytes", 100);
  // A length header claiming 2^40 bytes is refused at once, before any buffering.
  refuses(bytes({0x82, 0xff, 0, 0, 1, 0, 0, 0, 0, 0}), "more than 1000 bytes");
  refuses(client_frame(0x80, "x"), "continuation frame without a message");
  refuses(client_frame(0xc2, "x"), "reserved bits");
}

TEST(Nanover, FramesShowParticlesInNanometresAndBondsBetweenThem) {
  Scene scene;
  scene.units = microtubule_units();
  ChainSwarmParams c;
  c.chains = 2, c.length = 3;
  scene.system = build_chain_swarm(c);            // bead-spring chains, particles only
  scene.system.nodes.kind[1] = NodeKind::anchor;  // as if node 1 were an anchor
  NodeState state;
  state.position = scene.system.nodes.position;
  const FrameTopology t = frame_topology(scene.system);
  ASSERT_EQ(t.nodes.size(), scene.system.nodes.size() - 1);
  EXPECT_EQ(t.index[1], -1);
  for (std::size_t k = 0; k + 1 < t.bonds.size(); k += 2)
    EXPECT_TRUE(t.bonds[k] < t.nodes.size() && t.bonds[k + 1] < t.nodes.size());
  const NanoverUnits u(scene.units);
  EXPECT_NEAR(u.nm_per_length, scene.units.diameter_m * 1e9, 1e-9);
  const msgpack::Map full = full_frame(scene, t, state, u, 0);
  const Value frame = full;
  EXPECT_EQ(frame.find("frame.index")->as_int(), 0);
  EXPECT_EQ(frame.find("particle.count")->as_int(), std::int64_t(t.nodes.size()));
  const auto p = msgpack::float32_values(frame.find("particle.positions")->as_bytes());
  ASSERT_EQ(p.size(), 3 * t.nodes.size());
  EXPECT_FLOAT_EQ(p[3], float(state.position[t.nodes[1]].x * u.nm_per_length));
  EXPECT_EQ(frame.find("particle.colors")->as_bytes().size(), 4 * t.nodes.size());
  EXPECT_EQ(frame.find("bond.pairs")->as_bytes().size(), 4 * t.bonds.size());
  const Value later = positions_frame(t, state, u, 10, 7);
  EXPECT_EQ(later.find("frame.index")->as_int(), 7);
  EXPECT_FALSE(later.find("bond.pairs"));  // only what changes
}

TEST(Nanover, InteractionsPullAsNanoversServerDoesAndRefuseNonsense) {
  Scene scene;
  scene.units = microtubule_units();
  ChainSwarmParams c;
  c.chains = 1, c.length = 2;
  scene.system = build_chain_swarm(c);
  NodeState state;
  state.position = scene.system.nodes.position;
  const FrameTopology t = frame_topology(scene.system);
  const NanoverUnits u(scene.units);
  const Vec3d centre = (state.position[0] + state.position[1]) * 0.5;
  const Vec3d target_nm = centre * u.nm_per_length + Vec3d{3, 0, 0};  // 3 nm along x
  const Value spring = msgpack::Map{
      {"position", msgpack::Array{target_nm.x, target_nm.y, target_nm.z}},
      {"particles", msgpack::Array{1, 0, 1}},
      {"interaction_type", "spring"},
      {"scale", 10.0}};
  const Interaction i = parse_interaction(spring, t.nodes.size());
  EXPECT_EQ(i.particles, (std::vector<std::uint32_t>{0, 1}));  // sorted, once each
  const auto pulls = interaction_traps(i, t, state, u, 1e300);
  ASSERT_EQ(pulls.size(), 2u);
  // NanoVer: F_i = scale k |d| / N with k = 2 kJ/(mol nm^2), |d| = 3 nm: 30 kJ/(mol nm) each.
  for (const TrapPull& p : pulls) {
    const Vec3d f = (p.target - state.position[p.node]) * p.stiffness;  // simulation units
    EXPECT_NEAR(f.x / u.force_per_kj_mol_nm, 30, 1e-9);
    EXPECT_NEAR(std::hypot(f.y, f.z), 0, 1e-12 * std::abs(f.x));  // rounding of the positions
  }
  // Gaussian (sigma 1 nm) at 3 nm: scale exp(-4.5) 3 / N; capped per particle by max_force.
  msgpack::Map g = spring.as_map();
  g[2].second = "gaussian";
  g.emplace_back("max_force", 0.01);
  const auto capped = interaction_traps(parse_interaction(g, 2), t, state, u, 1e300);
  const double f0 = norm(capped[0].target - state.position[capped[0].node]) * capped[0].stiffness;
  EXPECT_NEAR(f0 / u.force_per_kj_mol_nm, std::min(10 * std::exp(-4.5) * 3 / 2, 0.01), 1e-12);
  // The stability cap wins over NanoVer's stiffness.
  EXPECT_EQ(interaction_traps(i, t, state, u, 1e-3)[0].stiffness, 1e-3);

  const auto refused = [&](msgpack::Map m, const std::string& what) {
    try {
      parse_interaction(m, t.nodes.size());
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  msgpack::Map bad = spring.as_map();
  bad[1].second = msgpack::Array{5};
  refused(bad, "particle 5 is not one of the 2");
  bad = spring.as_map();
  bad[0].second = msgpack::Array{1, 2};
  refused(bad, "3 numbers");
  bad = spring.as_map();
  bad[2].second = "magnet";
  refused(bad, "interaction_type 'magnet'");
  bad = spring.as_map();
  bad.erase(bad.begin() + 1);
  refused(bad, "without 'particles'");
}

}  // namespace
}  // namespace tsg::test
