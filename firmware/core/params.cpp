#include "firmware/core/params.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "firmware/core/byte_codec.hpp"
#include "firmware/core/crc32.hpp"

namespace harmoni::core {

const char* param_type_name(ParamType t) {
  switch (t) {
    case ParamType::Float:
      return "float";
    case ParamType::Int:
      return "int";
    case ParamType::Bool:
      return "bool";
  }
  return "?";
}

const char* param_status_name(ParamStatus s) {
  switch (s) {
    case ParamStatus::kOk:
      return "ok";
    case ParamStatus::kUnknownParam:
      return "unknown parameter";
    case ParamStatus::kWrongType:
      return "wrong type";
    case ParamStatus::kNotFinite:
      return "not a finite number";
    case ParamStatus::kOutOfRange:
      return "out of range";
    case ParamStatus::kNotLiveWhileMoving:
      return "not live-tunable while moving";
    case ParamStatus::kBatchTooLarge:
      return "too many parameters in one change";
    case ParamStatus::kDuplicateInBatch:
      return "parameter given twice in one change";
    case ParamStatus::kInconsistent:
      return "inconsistent with another parameter";
  }
  return "?";
}

namespace {

// Ids are small and stable: a table from id to row, built at compile time, makes every
// ParamStore::get one load instead of a scan of the table.
constexpr std::size_t kMaxParamId = 1023;
struct IdIndex {
  std::uint16_t row[kMaxParamId + 1];
};
constexpr IdIndex make_id_index() {
  IdIndex t{};
  for (auto& r : t.row) r = static_cast<std::uint16_t>(kParamCount);
  for (std::size_t i = 0; i < kParamCount; ++i)
    t.row[kParamTable[i].id] = static_cast<std::uint16_t>(i);
  return t;
}
constexpr IdIndex kIdIndex = make_id_index();
static_assert(
    [] {
      for (const auto& d : kParamTable) {
        if (d.id > kMaxParamId) return false;
      }
      return true;
    }(),
    "parameter ids must stay below 1024");
static_assert(
    [] {
      for (const auto& d : kParamTable) {
        for (const std::uint16_t retired : kRetiredParamIds) {
          if (d.id == retired) return false;
        }
      }
      return true;
    }(),
    "a parameter uses a retired id (kRetiredParamIds): give it the next free id instead");

}  // namespace

std::size_t param_index(std::uint16_t id) {
  return id <= kMaxParamId ? kIdIndex.row[id] : kParamCount;
}

const ParamDef* find_param(std::uint16_t id) {
  const std::size_t i = param_index(id);
  return i < kParamCount ? &kParamTable[i] : nullptr;
}

const ParamDef* find_param(const char* name) {
  if (name == nullptr) return nullptr;
  for (const auto& d : kParamTable) {
    if (std::strcmp(d.name, name) == 0) return &d;
  }
  return nullptr;
}

char* format_param_result(const ParamResult& r, char* buf, std::size_t cap) {
  if (cap == 0) return buf;
  const ParamDef* d = find_param(r.id);
  const char* name = d ? d->name : "?";
  switch (r.status) {
    case ParamStatus::kOk:
      std::snprintf(buf, cap, "ok");
      break;
    case ParamStatus::kUnknownParam:
      std::snprintf(buf, cap, "unknown parameter id %u", static_cast<unsigned>(r.id));
      break;
    case ParamStatus::kWrongType:
      std::snprintf(buf, cap, "%s is of type %s; %s", name, d ? param_type_name(d->type) : "?",
                    d && d->type == ParamType::Bool  ? "give true or false"
                    : d && d->type == ParamType::Int ? "give a whole number"
                                                     : "give a number");
      break;
    case ParamStatus::kNotFinite:
      std::snprintf(buf, cap, "%s must be a finite number (got %g)", name, r.value);
      break;
    case ParamStatus::kOutOfRange:
      std::snprintf(buf, cap, "%s = %g is out of range [%g, %g] %s", name, r.value,
                    d ? d->min : 0.0, d ? d->max : 0.0, d ? d->unit : "");
      break;
    case ParamStatus::kNotLiveWhileMoving:
      std::snprintf(buf, cap, "%s is not live-tunable: stop the robots before changing it", name);
      break;
    case ParamStatus::kBatchTooLarge:
      std::snprintf(buf, cap, "at most %u parameters can change at once",
                    static_cast<unsigned>(kMaxParamBatch));
      break;
    case ParamStatus::kDuplicateInBatch:
      std::snprintf(buf, cap, "%s is given twice in one change", name);
      break;
    case ParamStatus::kInconsistent: {
      const ParamPairRule* rule = find_pair_rule(r.id);
      const ParamDef* lo = rule ? find_param(static_cast<std::uint16_t>(rule->lo)) : nullptr;
      const ParamDef* hi = rule ? find_param(static_cast<std::uint16_t>(rule->hi)) : nullptr;
      if (lo == nullptr || hi == nullptr) {
        std::snprintf(buf, cap, "%s = %g is inconsistent with another parameter", name, r.value);
        break;
      }
      std::snprintf(buf, cap, "%s = %g %s: %s must be %s %s (%s)", name, r.value,
                    lo == d ? "is too large" : "is too small", lo->name,
                    rule->strict ? "below" : "at most", hi->name, rule->why);
      break;
    }
  }
  return buf;
}

std::uint32_t param_table_hash() {
  std::uint32_t crc = 0;
  for (const auto& d : kParamTable) {
    std::uint8_t buf[1024];
    ByteWriter w(buf, sizeof buf);
    w.u16(d.id);
    w.str(d.name);
    w.u8(static_cast<std::uint8_t>(d.type));
    w.f64(d.def);
    w.f64(d.min);
    w.f64(d.max);
    w.str(d.unit);
    w.u8(d.live ? 1 : 0);
    crc = crc32(buf, w.size(), crc);
  }
  return crc;
}

const ParamPairRule* find_pair_rule(std::uint16_t id) {
  for (const ParamPairRule& rule : kParamPairRules) {
    if (static_cast<std::uint16_t>(rule.lo) == id || static_cast<std::uint16_t>(rule.hi) == id) {
      return &rule;
    }
  }
  return nullptr;
}

void ParamStore::reset_to_defaults() {
  for (std::size_t i = 0; i < kParamCount; ++i) values_[i] = kParamTable[i].def;
}

ParamResult ParamStore::check(const ParamAssignment& a, bool moving) {
  ParamResult r;
  r.id = a.id;
  r.value = a.value.value;
  const ParamDef* d = find_param(a.id);
  if (d == nullptr) {
    r.status = ParamStatus::kUnknownParam;
    return r;
  }
  const double v = a.value.value;
  // NaN and inf are refused before the type check: they are not numbers of any type.
  if (!std::isfinite(v)) {
    r.status = ParamStatus::kNotFinite;
    return r;
  }
  const ParamType t = a.value.type;
  bool type_ok = false;
  switch (d->type) {
    case ParamType::Float:
      type_ok = (t == ParamType::Float || t == ParamType::Int);
      break;
    case ParamType::Int:
      type_ok = (t == ParamType::Int && std::floor(v) == v);
      break;
    case ParamType::Bool:
      type_ok = (t == ParamType::Bool && (v == 0.0 || v == 1.0));
      break;
  }
  if (!type_ok) {
    r.status = ParamStatus::kWrongType;
    return r;
  }
  if (v < d->min || v > d->max) {
    r.status = ParamStatus::kOutOfRange;
    return r;
  }
  if (moving && !d->live) {
    r.status = ParamStatus::kNotLiveWhileMoving;
    return r;
  }
  return r;
}

ParamResult ParamStore::apply_batch(const ParamAssignment* items, std::size_t n, bool moving) {
  ParamResult r;
  if (n > kMaxParamBatch) {
    r.status = ParamStatus::kBatchTooLarge;
    return r;
  }
  for (std::size_t i = 0; i < n; ++i) {
    r = check(items[i], moving);
    r.index = static_cast<std::uint8_t>(i);
    if (!r.ok()) return r;
    for (std::size_t k = 0; k < i; ++k) {
      if (items[k].id == items[i].id) {
        r.status = ParamStatus::kDuplicateInBatch;
        return r;
      }
    }
  }
  r = check_together(items, n);
  if (!r.ok()) return r;
  for (std::size_t i = 0; i < n; ++i) values_[param_index(items[i].id)] = items[i].value.value;
  if (n > 0) ++change_count_;
  return ParamResult{};
}

ParamResult ParamStore::check_together(const ParamAssignment* items, std::size_t n) const {
  ParamResult r;
  for (const ParamPairRule& rule : kParamPairRules) {
    const auto lo_id = static_cast<std::uint16_t>(rule.lo);
    const auto hi_id = static_cast<std::uint16_t>(rule.hi);
    double lo = get(rule.lo);
    double hi = get(rule.hi);
    std::size_t first = n;  // the first item of the batch that names lo or hi
    for (std::size_t i = 0; i < n; ++i) {
      if (items[i].id == lo_id) lo = items[i].value.value;
      if (items[i].id == hi_id) hi = items[i].value.value;
      if ((items[i].id == lo_id || items[i].id == hi_id) && first == n) first = i;
    }
    const bool ok = rule.strict ? lo < hi : lo <= hi;
    if (ok) continue;
    r.status = ParamStatus::kInconsistent;
    // Neither in the batch only when the store itself is out of order (it never is: every
    // change went through here); then the rule's own lo is named.
    r.id = first < n ? items[first].id : lo_id;
    r.index = static_cast<std::uint8_t>(first < n ? first : 0);
    r.value = first < n ? items[first].value.value : lo;
    return r;
  }
  return r;
}

}  // namespace harmoni::core
