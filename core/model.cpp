#include "model.hpp"

namespace deburr {

namespace {
const Settings& validated(const Settings& settings) {
  settings.validate();
  return settings;
}
}  // namespace

Model::Model(const Settings& settings)
    : settings_(validated(settings)),
      grid_(settings_),
      rules_(settings_),
      steps_per_control_(settings_.steps_per_control()) {}

}  // namespace deburr
