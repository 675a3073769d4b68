#pragma once
#include <string>
#include <vector>

namespace beatfield::data {

// Region labels of the built-in and imported heart-in-torso models. Myocardium 1-4 follow the
// Strocchi 2020 label map (1 LV, 2 RV, 3 LA, 4 RA).
enum Label : int {
  kOutside = 0,
  kLvMyocardium = 1,
  kRvMyocardium = 2,
  kLaMyocardium = 3,
  kRaMyocardium = 4,
  kValvePlane = 5, // atrioventricular annulus and the four valves: passive, non-excitable
  kVesselWall = 6, // aorta, pulmonary trunk, venae cavae, pulmonary veins
  kEpicardialFat = 7,
  kLvBlood = 11,
  kRvBlood = 12,
  kLaBlood = 13,
  kRaBlood = 14,
  kVesselBlood = 15,
  kPericardialLayer = 20,  // the thin layer remeshed when the heart moves
  kSurroundingTissue = 21, // pericardial sac and mediastinum: the fixed wall of the heart cavity
  kTorso = 30,             // bulk: skeletal muscle, subcutaneous fat, connective tissue
  kLeftLung = 31,
  kRightLung = 32,
  kLiver = 33,
  kSpine = 34,
  kSternum = 35,
};

struct LabelInfo {
  int label;
  std::string name; // used as the study-file key for conductivities
};
const std::vector<LabelInfo>& model_labels();
// Name of a label ("lv_myocardium", ...); throws for a label that is not in the model.
const std::string& label_name(int label);
int label_from_name(const std::string& name); // -1 when unknown

inline bool is_myocardium(int l) {
  return l >= kLvMyocardium && l <= kRaMyocardium;
}
inline bool is_ventricular(int l) {
  return l == kLvMyocardium || l == kRvMyocardium;
}
inline bool is_atrial(int l) {
  return l == kLaMyocardium || l == kRaMyocardium;
}
inline bool is_blood(int l) {
  return l >= kLvBlood && l <= kVesselBlood;
}
// Cardiac solid tissue of the mechanics mesh: myocardium, valves, vessel walls, fat.
inline bool is_heart_solid(int l) {
  return l >= kLvMyocardium && l <= kEpicardialFat;
}
// Everything that moves with the heart in the conductor (solid tissue and blood pools).
inline bool is_heart(int l) {
  return is_heart_solid(l) || is_blood(l);
}

} // namespace beatfield::data
