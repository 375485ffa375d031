#include "scene/object_types.h"

#include "scene/scene.h"

namespace tsg {

ObjectNodes ObjectBuilder::build_along(System&, const CentreLine&, std::uint32_t) const {
  throw ParameterError("only tensegrity filaments follow a path");
}

const std::vector<ObjectType>& object_types() {
  static const std::vector<ObjectType> types = {
      tensegrity_object_type(), spring_compound_object_type(), molecule_object_type()};
  return types;
}

const ObjectType* find_object_type(const std::string& name) {
  for (const ObjectType& t : object_types())
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace tsg
