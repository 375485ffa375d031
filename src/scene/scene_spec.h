// The tables of a scene file that are not a model's own parameters (those live beside their
// structs: Environment, Units, TensegrityParams, HandConfig, ...): the run, the outputs, an
// object's placement, loads, shapes, joints, traps and triggers. Each declares its keys once,
// in its parameter table (core/parameters.h).
#pragma once

#include <cstdint>
#include <string>

#include "core/parameters.h"
#include "model/spring_compound.h"
#include "scene/scene.h"

namespace tsg {

struct UnitsPreset {
  std::string preset = "simulation";
};

// The keys every [[object]] has, whatever its type.
struct ObjectCommon {
  std::string name;
  std::string type = "tensegrity";
  Indices fix_anchor_sets, fix_particles;
  double b_factor = 0;
};

struct PlacementSpec {
  std::string placement = "explicit";
  Vec3d origin{}, direction{1, 0, 0};
  Points path;
  bool smooth = false;
  Size3 lattice_count{1, 1, 1};
  Vec3d lattice_spacing{5, 5, 5};
  std::uint32_t count = 1;
  Vec3d box_min{}, box_max{};
  std::uint64_t placement_seed = 1;
};

struct LoadSpec {
  std::uint32_t end_particles = 1;
  Vec3d force{};
};

struct ShapeSpec {
  std::string name;
  Points path;
  bool smooth = false;
};

struct JointSpec {
  std::string type = "ball_and_socket";
  std::string a, b;
  double k_spring = 0.1;
  Vec3d hinge_axis{};  // [0, 0, 0]: across the connection
};

struct TrapSpec {
  std::string object;
  std::uint64_t particle = 0;
  Vec3d offset{};
  double stiffness = 0.01;
  std::uint64_t release = 0;
};

struct TriggerSpec {
  std::uint64_t cycle = 0;
  std::string object, shape;
};

template <>
const ParameterTable<UnitsPreset>& parameters<UnitsPreset>();
template <>
const ParameterTable<Scene>& parameters<Scene>();  // [run]
template <>
const ParameterTable<SceneOutput>& parameters<SceneOutput>();
template <>
const ParameterTable<ObjectCommon>& parameters<ObjectCommon>();
template <>
const ParameterTable<PlacementSpec>& parameters<PlacementSpec>();
template <>
const ParameterTable<LoadSpec>& parameters<LoadSpec>();
template <>
const ParameterTable<ShapeSpec>& parameters<ShapeSpec>();
template <>
const ParameterTable<JointSpec>& parameters<JointSpec>();
template <>
const ParameterTable<TrapSpec>& parameters<TrapSpec>();
template <>
const ParameterTable<TriggerSpec>& parameters<TriggerSpec>();
template <>
const ParameterTable<HandsSetup>& parameters<HandsSetup>();  // [hands]' own

}  // namespace tsg
