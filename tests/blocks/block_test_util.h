// Helpers for the block-family tests (math, logic, drive, formation, control).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>

#include "blocks/library.h"
#include "engine/run/harness.h"

namespace formica::testing {

using Outputs = std::map<std::string, Value>;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline Value v2(double x, double z) {
  return Value::vec2(x, z);
}
inline Value pose(double x, double z, double h) {
  return Value::pose(x, z, h);
}

/// One wave through a fresh block; fails the test if the block does not compile.
inline Outputs once(const std::string& type, const std::map<std::string, Value>& in,
                    nlohmann::ordered_json params = nlohmann::ordered_json::object()) {
  BlockHarness h(standard_library(), type, std::move(params));
  EXPECT_TRUE(h.ok()) << format_diagnostics(h.diagnostics());
  return h.fire(in);
}

/// The number on an output, failing the test if it was not emitted.
inline double num(const Outputs& out, const std::string& port) {
  auto it = out.find(port);
  if (it == out.end() || !it->second.is_numeric()) {
    ADD_FAILURE() << "no number on output '" << port << "'";
    return kNaN;
  }
  return it->second.as_number();
}

inline bool flag(const Outputs& out, const std::string& port) {
  auto it = out.find(port);
  if (it == out.end() || !it->second.is_bool()) {
    ADD_FAILURE() << "no bool on output '" << port << "'";
    return false;
  }
  return it->second.as_bool();
}

inline double x_of(const Outputs& out, const std::string& port) {
  auto it = out.find(port);
  if (it == out.end() || !it->second.is_record()) {
    ADD_FAILURE() << "no record on output '" << port << "'";
    return kNaN;
  }
  return it->second.field(0).as_number();
}
inline double z_of(const Outputs& out, const std::string& port) {
  auto it = out.find(port);
  if (it == out.end() || !it->second.is_record()) return kNaN;
  return it->second.field(1).as_number();
}

/// Outputs other than the implicit `error` (which the harness reports for faults).
inline size_t data_outputs(const Outputs& out) {
  return out.size() - out.count("error");
}

/// The code of the last fault raised, or "" if none.
inline std::string last_fault(const BlockHarness& h) {
  auto f = h.faults();
  return f.empty() ? std::string() : f.back().code;
}

/// A block fails to load with `code`, and the diagnostic names `param`.
inline ::testing::AssertionResult rejects_param(const std::string& type,
                                                nlohmann::ordered_json params,
                                                const std::string& code, const std::string& param) {
  BlockHarness h(standard_library(), type, std::move(params));
  if (h.ok()) return ::testing::AssertionFailure() << type << " loaded";
  for (const auto& d : h.diagnostics().items()) {
    if (d.code == code && d.message.find("'" + param + "'") != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
  }
  return ::testing::AssertionFailure()
         << type << ": no " << code << " naming '" << param << "' in:\n"
         << format_diagnostics(h.diagnostics());
}

/// The engine refuses to send a non-finite value on any wire (FireContext::emit raises
/// value.non_finite at the producer), so a NaN fed through the harness is stopped before the
/// block; the block's own check (<family>.non_finite) is the second line of defence, for
/// values that reach it another way. Either fault proves the NaN went no further.
inline bool is_non_finite_fault(const std::string& code, const std::string& family) {
  return code == "value.non_finite" || code == family + ".non_finite";
}

/// A plausible finite value of a type, or a NaN-bearing one when `poison`.
inline Value sample(const Type& t, bool poison) {
  double n = poison ? kNaN : 0.5;
  switch (t.kind()) {
    case Kind::Bool:
      return Value(true);
    case Kind::Int:
      return Value(1);
    case Kind::Number:
      return Value(n);
    case Kind::Any:
      return Value(1);
    case Kind::String:
      return Value("square");
    case Kind::List:
      return Value::list({Value(1.0), Value(n), Value(2.0)});
    case Kind::Record: {
      std::vector<Value> fields;
      for (size_t i = 0; i < t.fields().size(); ++i) fields.push_back(Value(i == 0 ? n : 0.25));
      return Value::record(t, std::move(fields));
    }
  }
  return Value();
}

inline bool carries_numbers(const Type& t) {
  return t.kind() == Kind::Number || t.kind() == Kind::List || t.kind() == Kind::Record;
}

/// For every block of a family, every immediate input that carries numbers (not `any`): a NaN there
/// (all other inputs finite) raises <family>.non_finite and no data output is emitted.
inline void expect_family_rejects_non_finite(const std::string& family,
                                             const std::set<std::string>& skip = {}) {
  const BlockRegistry& lib = standard_library();
  int checked = 0;
  for (const BlockInfo& b : lib.all()) {
    if (b.family != family || skip.count(b.type)) continue;
    for (size_t poisoned = 0; poisoned < b.inputs.size(); ++poisoned) {
      const PortInfo& p = b.inputs[poisoned];
      if (p.deferred || !carries_numbers(p.type)) continue;
      BlockHarness h(standard_library(), b.type);
      ASSERT_TRUE(h.ok()) << b.type << "\n" << format_diagnostics(h.diagnostics());
      // A block firing on any input legitimately fires on the others once the NaN is
      // stopped, so it gets the poisoned input alone.
      std::map<std::string, Value> in;
      for (size_t i = 0; i < b.inputs.size(); ++i) {
        if (b.inputs[i].deferred || (b.rule == FireRule::Any && i != poisoned)) continue;
        in[b.inputs[i].name] = sample(b.inputs[i].type, i == poisoned);
      }
      Outputs out = h.fire(in);
      EXPECT_EQ(data_outputs(out), 0u) << b.type << " emitted with NaN on " << p.name;
      EXPECT_TRUE(is_non_finite_fault(last_fault(h), family))
          << b.type << " with NaN on " << p.name << ": " << last_fault(h);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

/// Every block of a family, and each of its ports and parameters, has a doc string (the
/// catalog, docs/blocks.md, is generated from them).
inline void expect_family_documented(const std::string& family) {
  int blocks = 0;
  for (const BlockInfo& b : standard_library().all()) {
    if (b.family != family) continue;
    ++blocks;
    EXPECT_FALSE(b.doc.empty()) << b.type;
    for (const auto& p : b.inputs) EXPECT_FALSE(p.doc.empty()) << b.type << " input " << p.name;
    for (const auto& p : b.outputs) EXPECT_FALSE(p.doc.empty()) << b.type << " output " << p.name;
    for (const auto& p : b.params) EXPECT_FALSE(p.doc.empty()) << b.type << " param " << p.name;
  }
  EXPECT_GT(blocks, 0) << family;
}

}  // namespace formica::testing
