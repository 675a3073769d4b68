#include "data/model_labels.hpp"

#include "core/error.hpp"

namespace beatfield::data {

const std::vector<LabelInfo>& model_labels() {
  static const std::vector<LabelInfo> labels = {
      {kLvMyocardium, "lv_myocardium"},
      {kRvMyocardium, "rv_myocardium"},
      {kLaMyocardium, "la_myocardium"},
      {kRaMyocardium, "ra_myocardium"},
      {kValvePlane, "valve_plane"},
      {kVesselWall, "vessel_wall"},
      {kEpicardialFat, "epicardial_fat"},
      {kLvBlood, "lv_blood"},
      {kRvBlood, "rv_blood"},
      {kLaBlood, "la_blood"},
      {kRaBlood, "ra_blood"},
      {kVesselBlood, "vessel_blood"},
      {kPericardialLayer, "pericardial_layer"},
      {kSurroundingTissue, "surrounding_tissue"},
      {kTorso, "torso"},
      {kLeftLung, "left_lung"},
      {kRightLung, "right_lung"},
      {kLiver, "liver"},
      {kSpine, "spine"},
      {kSternum, "sternum"},
  };
  return labels;
}

const std::string& label_name(int label) {
  for (const auto& l : model_labels())
    if (l.label == label) return l.name;
  throw Error("label " + std::to_string(label) + " is not a beatfield model label");
}

int label_from_name(const std::string& name) {
  for (const auto& l : model_labels())
    if (l.name == name) return l.label;
  return -1;
}

} // namespace beatfield::data
