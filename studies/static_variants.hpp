#pragma once
#include "core/io/xdmf.hpp"
#include "ecg/ecg_record.hpp"
#include "studies/conductor_motion.hpp"
#include "studies/moving_torso_forward.hpp"

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace beatfield {

// The static configurations of Moss et al. 2021: the dynamic beat's Vm on one fixed geometry.
inline const std::array<std::string, 3> kStaticVariants = {"enddiastatic", "enddiastolic",
                                                           "endsystolic"};

// A dynamic run's LV volume curve and phases, read back from its circulation.csv.
struct VolumeCurve {
  std::vector<double> t_ms, lv_ml;
  std::vector<std::string> phase;
};
VolumeCurve read_volume_curve(const std::filesystem::path& circulation_csv);

struct VariantFrame {
  std::string name;
  double t_ms = 0;
  int heart_frame = 0; // frame of the dynamic run's heart.xdmf
};
// The variants' frames among the heart frames (times frame_ms): end-diastasis the last frame
// before atrial contraction starts (the beat's first when it starts with it), end-diastole the
// LV volume maximum before ejection, end-systole the LV volume minimum; a finite given_ms[k]
// takes the heart frame nearest to it instead. Error when the curve has no ejection.
std::vector<VariantFrame> variant_frames(const VolumeCurve& curve,
                                         const std::vector<double>& frame_ms,
                                         const std::array<double, 3>& given_ms);

// The conductor moved to the variant's frame (one remesh). Where that frame's conductor cannot
// be built, the nearest heart frame that can, at most forward.max_held_frames() frames away (the
// earlier first at equal distance), as the dynamic beat holds such a frame on the last one;
// `failed` gets each frame that could not be built, with its reason. Error naming every frame
// tried when none can.
VariantFrame move_to_variant_frame(MovingTorsoForward& forward, const VariantFrame& wanted,
                                   const std::vector<double>& frame_ms,
                                   const std::function<ConductorMotion(int)>& motion_of_frame,
                                   std::vector<std::string>& failed);

struct StaticVariant {
  VariantFrame frame;
  ecg::EcgRecord leads;    // the 12 leads at every Vm frame
  Eigen::MatrixXd bspm_mV; // body-surface nodes x Vm frames
};
// The forward problem on the conductor as moved to the frame (one factorization) for every
// frame of Vm (field vm_mV on the EP nodes).
StaticVariant evaluate_static_variant(MovingTorsoForward& forward, const io::XdmfReader& vm_frames,
                                      const VariantFrame& frame);

} // namespace beatfield
