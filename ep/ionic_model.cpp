#include "ep/ionic_model.hpp"

#include "core/error.hpp"
#include "ep/courtemanche_1998.hpp"
#include "ep/mitchell_schaeffer.hpp"
#include "ep/ohara_rudy_2011.hpp"
#include "ep/ten_tusscher_2006.hpp"

namespace beatfield::ep {

std::vector<std::string> ionic_model_ids() {
  return {"ms",          "tt2006-endo", "tt2006-m",          "tt2006-epi",     "ord-endo",
          "ord-m",       "ord-epi",     "ord-original-endo", "ord-original-m", "ord-original-epi",
          "courtemanche"};
}

namespace {

template <bool kDutta> std::unique_ptr<IonicModel> make_ord(const std::string& type) {
  using C = typename OHaraRudy2011<kDutta>::CellType;
  const C c = type == "endo" ? C::Endo : type == "m" ? C::M : C::Epi;
  return std::make_unique<OHaraRudy2011Model<kDutta>>(c);
}

} // namespace

std::unique_ptr<IonicModel> make_ionic_model(const std::string& id) {
  using C = TenTusscher2006::CellType;
  if (id == "ms") return std::make_unique<MitchellSchaefferModel>();
  if (id == "courtemanche") return std::make_unique<Courtemanche1998Model>();
  if (id == "tt2006-endo") return std::make_unique<TenTusscher2006Model>(C::Endo);
  if (id == "tt2006-m") return std::make_unique<TenTusscher2006Model>(C::M);
  if (id == "tt2006-epi") return std::make_unique<TenTusscher2006Model>(C::Epi);
  for (const char* type : {"endo", "m", "epi"}) {
    if (id == std::string("ord-") + type) return make_ord<true>(type);
    if (id == std::string("ord-original-") + type) return make_ord<false>(type);
  }
  std::string known;
  for (const auto& k : ionic_model_ids()) known += (known.empty() ? "" : ", ") + k;
  throw Error("unknown ionic model '" + id + "' (known: " + known + ")");
}

} // namespace beatfield::ep
