// A parameter struct as a JSON object, keyed as in scene files (core/parameters.h).
#pragma once

#include <nlohmann/json.hpp>

#include <type_traits>

#include "core/parameters.h"

namespace tsg {

TSG_MEMBER_ACCESS_BEGIN
template <class S>
nlohmann::json parameters_json(const S& s) {
  nlohmann::json out = nlohmann::json::object();
  for (const Field<S>& f : parameters<S>().fields)
    with_member(f, s, [&](const auto& v) {
      using T = std::decay_t<decltype(v)>;
      if constexpr (std::is_same_v<T, Vec3d>) {
        out[f.key] = {v.x, v.y, v.z};
      } else if constexpr (std::is_same_v<T, Points>) {
        nlohmann::json points = nlohmann::json::array();
        for (const Vec3d& p : v) points.push_back({p.x, p.y, p.z});
        out[f.key] = points;
      } else {
        out[f.key] = v;
      }
    });
  return out;
}
TSG_MEMBER_ACCESS_END

}  // namespace tsg
