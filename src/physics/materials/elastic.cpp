#include "gransph/physics/materials/elastic.hpp"

namespace gransph {

MaterialLaw elastic_law() {
  MaterialLaw law;
  law.name = "elastic";
  law.summary = "linear Jaumann-rate elasticity, no yield (tensile-instability benchmarks)";
  law.read_options = [](OptionReader&, MaterialSettings&) { return std::vector<std::string>{}; };
  law.finish = [](MaterialSettings&) {};
  law.create = [](const MaterialSettings& m) -> std::unique_ptr<Material> {
    return std::make_unique<ElasticMaterial>(m);
  };
  return law;
}

}  // namespace gransph
