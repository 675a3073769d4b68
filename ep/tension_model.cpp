#include "ep/tension_model.hpp"

#include "core/error.hpp"
#include "ep/land_2017.hpp"
#include "ep/rice_2008.hpp"

namespace beatfield::ep {

std::vector<std::string> tension_model_ids() {
  return {"land2017", "rice2008"};
}

std::unique_ptr<TensionModel> make_tension_model(const std::string& id) {
  if (id == "land2017") return std::make_unique<Land2017>();
  if (id == "rice2008") return std::make_unique<Rice2008>();
  throw Error("unknown tension model '" + id + "' (known: land2017, rice2008)");
}

} // namespace beatfield::ep
