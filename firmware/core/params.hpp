#pragma once
// The parameter table and its store. The table (param_list.inc) is the one definition that the
// firmware, the host tools and the log header read. Changes arrive as a batch in the cycle
// input, are checked against the table and applied all together at the frame boundary, or not at
// all; every refusal carries its reason.
#include <cstddef>
#include <cstdint>

namespace harmoni::core {

enum class ParamType : std::uint8_t { Float = 0, Int = 1, Bool = 2 };

struct ParamDef {
  std::uint16_t id;
  const char* name;
  ParamType type;
  double def;
  double min;
  double max;
  const char* unit;
  bool live;
  const char* description;
};

enum class ParamId : std::uint16_t {
#define HARMONI_PARAM(e, id, name, type, def, min, max, unit, live, desc) e = id,  // NOLINT
#include "firmware/core/param_list.inc"
#undef HARMONI_PARAM
};

inline constexpr ParamDef kParamTable[] = {
#define HARMONI_PARAM(e, id, name, type, def, min, max, unit, live, desc) \
  {id, name, ParamType::type, def, min, max, unit, live, desc},
#include "firmware/core/param_list.inc"
#undef HARMONI_PARAM
};
inline constexpr std::size_t kParamCount = sizeof(kParamTable) / sizeof(kParamTable[0]);

// A parameter's default as the table gives it, at compile time: config structs take their
// defaults from here (`double k = core::kParamDefault<ParamId::kX>;`), so no default is written
// twice.
constexpr double param_default(ParamId id) {
  for (const ParamDef& d : kParamTable) {
    if (d.id == static_cast<std::uint16_t>(id)) return d.def;
  }
  return 0.0;  // unreachable: every ParamId names a row of the table
}
template <ParamId id>
inline constexpr double kParamDefault = param_default(id);

// Ids that once named a parameter and must never name another one (param_list.inc header).
inline constexpr std::uint16_t kRetiredParamIds[] = {1, 2, 318};

// A value as the host sends it: its type as written (1.5 is Float, 3 is Int, true is Bool).
struct ParamValue {
  ParamType type = ParamType::Float;
  double value = 0.0;
};

struct ParamAssignment {
  std::uint16_t id = 0;
  ParamValue value{};
};

enum class ParamStatus : std::uint8_t {
  kOk = 0,
  kUnknownParam,
  kWrongType,
  kNotFinite,
  kOutOfRange,
  kNotLiveWhileMoving,
  kBatchTooLarge,
  kDuplicateInBatch,
  kInconsistent,  // the change would put two parameters that go together out of order
};

struct ParamResult {
  ParamStatus status = ParamStatus::kOk;
  std::uint16_t id = 0;    // the parameter that was refused
  std::uint8_t index = 0;  // its position in the batch
  double value = 0.0;      // the value that was refused
  bool ok() const { return status == ParamStatus::kOk; }
};

inline constexpr std::size_t kMaxParamBatch = 16;

// Two parameters that only make sense together: `lo` must stay below `hi` (or at most equal to
// it, when !strict). Every batch and every persisted-parameter load is checked against all of
// them on the values it would leave; each parameter is in at most one rule, so a refusal names
// its partner. The defaults satisfy every rule (params_test).
struct ParamPairRule {
  ParamId lo;
  ParamId hi;
  bool strict;
  const char* why;  // completes "LO = V ... HI: WHY"
};
inline constexpr ParamPairRule kParamPairRules[] = {
    {ParamId::kModesGraspMin, ParamId::kModesGraspMax, false,
     "the nearest graspable distance cannot be beyond the farthest"},
    {ParamId::kNavLidarMarkRange, ParamId::kNavLidarClearRange, false,
     "beams must clear at least as far as they mark, or stale obstacles stay"},
    {ParamId::kNavLidarMinRange, ParamId::kNavLidarMaxRange, true, "no return would be kept"},
    {ParamId::kNavMapVbInner, ParamId::kNavMapVbOuter, true,
     "the dead band VB_i lies inside VB_e (eq. 7)"},
    {ParamId::kNavFootprintRear, ParamId::kNavFootprintLength, true,
     "the rear axle lies inside the footprint"},
    {ParamId::kBaseMaxCentralSteer, ParamId::kBaseMaxInnerSteer, false,
     "the inner wheel turns further than the central (bicycle) angle"},
    {ParamId::kNavScanStaleFrames, ParamId::kNavScanLostFrames, true,
     "a scan goes stale (slow) before it is lost (stop)"},
};
// The rule `id` is in, or nullptr.
const ParamPairRule* find_pair_rule(std::uint16_t id);

const char* param_type_name(ParamType t);
const char* param_status_name(ParamStatus s);
const ParamDef* find_param(std::uint16_t id);
const ParamDef* find_param(const char* name);
std::size_t param_index(std::uint16_t id);  // kParamCount if unknown

// Writes a one-sentence reason, e.g. "arm.hold.damping_lra = 50 is out of range [0, 20]
// Nm*s/rad". Returns buf.
char* format_param_result(const ParamResult& r, char* buf, std::size_t cap);

// CRC32 over every definition (id, name, type, default, range, unit, live): the log header and
// the persisted parameter file carry it, so a mismatch between builds is caught.
std::uint32_t param_table_hash();

class ParamStore {
 public:
  ParamStore() { reset_to_defaults(); }
  void reset_to_defaults();

  double get(ParamId id) const { return values_[param_index(static_cast<std::uint16_t>(id))]; }
  std::int32_t get_int(ParamId id) const { return static_cast<std::int32_t>(get(id)); }
  bool get_bool(ParamId id) const { return get(id) != 0.0; }
  double value_at(std::size_t index) const { return values_[index]; }

  // Checks one assignment without applying it.
  static ParamResult check(const ParamAssignment& a, bool moving);
  // Checks every assignment, then applies all of them, or none if any is refused (one by one,
  // then the pair rules on the values the batch would leave).
  ParamResult apply_batch(const ParamAssignment* items, std::size_t n, bool moving);
  // The pair rules (kParamPairRules) on this store's values with items (any number, each
  // already checked alone) put on top: kOk, or kInconsistent naming the first item of a broken
  // rule. Changes nothing.
  ParamResult check_together(const ParamAssignment* items, std::size_t n) const;

  std::uint32_t change_count() const { return change_count_; }

 private:
  double values_[kParamCount]{};
  std::uint32_t change_count_ = 0;
};

}  // namespace harmoni::core
