#include "zoo/precision.h"

#include <ATen/autocast_mode.h>
#include <ATen/core/Tensor.h>
#include <fmt/format.h>

#include <optional>

#include "zoo/cpu.h"
#include "zoo/error.h"

namespace zoo {

namespace {

std::optional<Precision> parse(const std::string& name) {
  if (name == "fp32") return Precision::kFloat32;
  if (name == "bf16") return Precision::kBFloat16;
  if (name == "bf16-recurrent")
    return cpu_has_bf16() ? Precision::kRecurrentBFloat16 : Precision::kFloat32;
  if (name == "auto") return cpu_has_bf16() ? Precision::kBFloat16 : Precision::kFloat32;
  return std::nullopt;
}

std::string expected(const std::string& name) {
  return fmt::format("expected \"fp32\", \"bf16\", \"bf16-recurrent\" or \"auto\", got \"{}\"",
                     name);
}

}  // namespace

Precision precision_from_name(const std::string& name, const std::string& where) {
  if (auto p = parse(name)) return *p;
  throw Error(where + ": " + expected(name));
}

Precision precision_from_config(const Config& table, const std::string& key) {
  const std::string name = table.get_string(key, "fp32");
  if (auto p = parse(name)) return *p;
  table.fail(key, expected(name));
}

std::string precision_name(Precision precision) {
  switch (precision) {
    case Precision::kBFloat16:
      return "bf16";
    case Precision::kRecurrentBFloat16:
      return "bf16-recurrent";
    case Precision::kFloat32:
      break;
  }
  return "fp32";
}

bool cpu_has_bf16() {
  return cpu::features().avx512_bf16;  // capped by ZOO_CPU_FEATURES (zoo/cpu.h)
}

namespace {
thread_local int recurrent_scopes = 0;  // open PrecisionScopes of bf16-recurrent
}  // namespace

bool recurrent_products_bf16() {
  return recurrent_scopes > 0 || (at::autocast::is_cpu_enabled() &&
                                  at::autocast::get_autocast_cpu_dtype() == at::kBFloat16);
}

PrecisionScope::PrecisionScope(Precision precision) {
  if (precision == Precision::kRecurrentBFloat16) {
    recurrent_ = true;
    ++recurrent_scopes;
  }
  if (precision != Precision::kBFloat16) return;
  active_ = true;
  was_enabled_ = at::autocast::is_cpu_enabled();
  previous_type_ = static_cast<int>(at::autocast::get_autocast_cpu_dtype());
  at::autocast::set_cpu_enabled(true);
  at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
  at::autocast::increment_nesting();
}

PrecisionScope::~PrecisionScope() {
  if (recurrent_) --recurrent_scopes;
  if (!active_) return;
  // The weights cast to bf16 are cached while any scope is open.
  if (at::autocast::decrement_nesting() == 0) at::autocast::clear_cache();
  at::autocast::set_cpu_enabled(was_enabled_);
  at::autocast::set_autocast_cpu_dtype(static_cast<at::ScalarType>(previous_type_));
}

// to_float is in batch.cpp, beside Prediction::to.

}  // namespace zoo
