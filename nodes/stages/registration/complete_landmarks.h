#pragma once
// The rest of a face's 68 landmarks from a few given ones: the reference,
// which has all 68, is registered onto the face with the given pairs as
// markers (non-rigid ICP), and each missing landmark is the face's vertex
// nearest to where the reference's landmark landed. The distance between
// the two is the landmark's residual: large where the reference's point
// floats past the face (a landmark the face may not have).
//
//   LandmarkCompletion c = complete_landmarks(ref_F, ref_V, ref_landmarks, F, V, given);
//   c.landmarks[k];   // given[k] where given, else found
//   c.residual[k];    // target units; 0 where given
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

#include "nodes/stages/registration/align_unmarked.h"
#include "nodes/stages/registration/articulate_reference.h"
#include "nodes/stages/registration/nonrigid_icp.h"

namespace furrow {

struct LandmarkCompletion {
  std::vector<int> landmarks;     // the face's vertex per landmark (-1 where the reference has none either)
  std::vector<double> residual;   // distance from the registered reference landmark to that vertex; 0 where given
  std::vector<bool> found;        // chosen here (not given)
  RegistrationReport registration;
  bool registered = false;         // false when every landmark was given: nothing to find
  bool automatic = false;          // fewer than 5 given: the face was found without markers
  UnmarkedAlignment alignment;     // how (when automatic): for the reference as bent
  std::vector<double> articulation_weights;  // per articulation given, the weight the reference was bent by (empty: not bent, e.g. every landmark given)
};

// Below the first fit of the markerless search (align_unmarked.h, over the
// whole reference) the mesh is not taken to hold a face like the
// reference's (a box: an error); below the second, over the inner face, the
// landmarks are rough. Measured: the procedural reference on procedural
// faces and heads 0.9 and more, on MediaPipe 0.74 and ICT 0.70 (landmarks
// about 1 cm off); ICT-FaceKit as the reference on MediaPipe 0.84 (0.11 cm).
constexpr double kLeastFaceFit = 0.45;
constexpr double kCloseFaceFit = 0.8;
// iBUG 17 on (brows, nose, eyes, mouth): the part of a face that the
// markerless search fits, where faces differ least (0-16 are the jaw line).
constexpr size_t kFirstInnerLandmark = 17;
// The markerless search's options for a reference with these landmarks:
// its inner face (iBUG 17 on) as the focus.
UnmarkedAlignmentOptions inner_face_search(const std::vector<int>& reference_landmarks);
// The expressions a reference is bent by, where it has them (ICT-FaceKit's
// and the procedural face's names): a face scanned with its mouth open or
// its eyes closed.
inline const std::vector<std::string> kReferenceArticulations = {"jawOpen", "eyeBlink", "eyeBlink_L", "eyeBlink_R"};
// A guessed marker's weight against a given one's.
constexpr double kGuessedMarkerWeight = 0.05;

// No place on the mesh fits the reference (a box; a reference of another
// extent than the face): a caller may offer another reference.
struct NoFaceFits : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `reference_landmarks` and `given` are in the same order (iBUG 68), -1
// where missing. With fewer than 5 given (none at all, say), the face is
// first found without markers (align_unmarked.h) and every landmark guessed
// from there; the given ones are kept. The reference is then bent by
// `articulations` (its jaw opened, its eyes closed: articulate_reference.h)
// as far as the face asks, from where the search or the given landmarks
// placed it, and registered so. Throws std::invalid_argument when the
// lists differ in length, NoFaceFits when no place on the mesh fits
// the reference.
LandmarkCompletion complete_landmarks(const Eigen::MatrixX3i& reference_F, const Eigen::MatrixX3d& reference_V,
                                      const std::vector<int>& reference_landmarks, const Eigen::MatrixX3i& F,
                                      const Eigen::MatrixX3d& V, const std::vector<int>& given,
                                      const std::vector<ReferenceArticulation>& articulations = {},
                                      const NonRigidIcpOptions& options = {});

}  // namespace furrow
