// Node types the other suites reach only through the shipped graphs, each
// run here on a small graph against an answer worked out independently.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <variant>

#include "base/geometry/mesh_arrays.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/values/face_frame_value.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/float_map.h"
#include "nodes/values/image.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::GraphRun;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {

class NodeTypes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::load_all_nodes(); }
  TempDir dir;
  fs::path cache() const { return dir.path / "cache"; }
  static double metric(const ValuePtr& v, const std::string& name) {
    const auto* m = dynamic_cast<const Metrics*>(v.get());
    if (!m || !m->find(name)) throw std::runtime_error("no metric " + name);
    return *m->find(name);
  }
};

// A neutral procedural face and the same face smiling: two meshes of one topology.
const char* kFaces = R"(nodes:
  model: {type: face.procedural}
  neutral: {type: face.instance, in: {model: model.model}}
  smile: {type: face.instance, in: {model: model.model}, params: {expressions: [mouthSmile_L=1, mouthSmile_R=1]}}
)";

}  // namespace

// mesh.distance: the RMS and largest distance between two poses, computed
// here from their positions; relative to the truth's own motion from a rest
// shape, a result equal to the rest is 1 (all of the motion missed).
TEST_F(NodeTypes, MeshDistanceIsTheRmsAndMaxOfThePositionsDifference) {
  GraphRun run(dir.write("g.yaml", std::string(kFaces) + R"(  d: {type: mesh.distance, in: {mesh: neutral.mesh, truth: smile.mesh}}
  missed: {type: mesh.distance, in: {mesh: neutral.mesh, truth: smile.mesh, rest: neutral.mesh}}
)"), cache());
  const Eigen::MatrixX3d a = positions_of(value_cast<Mesh>(run.value("neutral", "mesh"))->mesh);
  const Eigen::MatrixX3d b = positions_of(value_cast<Mesh>(run.value("smile", "mesh"))->mesh);
  const Eigen::VectorXd dist = (a - b).rowwise().norm();
  ASSERT_GT(dist.maxCoeff(), 0.1);
  EXPECT_NEAR(metric(run.value("d", "metrics"), "rms"), std::sqrt(dist.squaredNorm() / double(dist.size())), 1e-9);
  EXPECT_NEAR(metric(run.value("d", "metrics"), "max"), dist.maxCoeff(), 1e-9);
  EXPECT_NEAR(metric(run.value("missed", "metrics"), "relative"), 1.0, 1e-9);
}

// metrics.ratio and metrics.select on mesh.distance's metrics: the ratio is
// the two values divided; select keeps the names asked for, in that order,
// renamed; a name that is not there fails the node, naming those that are.
TEST_F(NodeTypes, MetricsRatioDividesAndMetricsSelectPicksAndRenamesInOrder) {
  GraphRun run(dir.write("g.yaml", std::string(kFaces) + R"(  d: {type: mesh.distance, in: {mesh: neutral.mesh, truth: smile.mesh}}
  ratio: {type: metrics.ratio, in: {metrics: d.metrics}, params: {name: peak_over_rms, numerator: max, denominator: rms}}
  picked: {type: metrics.select, in: {metrics: d.metrics}, params: {names: [max=largest, rms]}}
  missing: {type: metrics.select, in: {metrics: d.metrics}, params: {names: [median]}}
)"), cache(), RunOptions{.keep_going = true});
  const double rms = metric(run.value("d", "metrics"), "rms"), max = metric(run.value("d", "metrics"), "max");
  EXPECT_NEAR(metric(run.value("ratio", "metrics"), "peak_over_rms"), max / rms, 1e-12);
  const auto* picked = dynamic_cast<const Metrics*>(run.value("picked", "metrics").get());
  ASSERT_EQ(picked->values.size(), 2u);
  EXPECT_EQ(picked->values[0].first, "largest");
  EXPECT_EQ(picked->values[0].second, max);
  EXPECT_EQ(picked->values[1].first, "rms");
  EXPECT_EQ(run.status("missing"), NodeStatus::Failed);
  const std::string error = run.exec->results()[run.index("missing")].error;
  EXPECT_NE(error.find("median"), std::string::npos) << error;
  EXPECT_NE(error.find("rms"), std::string::npos) << error;  // the names there are
}

// seq.repeat: one value as many times as `like` has frames, at its times.
TEST_F(NodeTypes, SeqRepeatGivesTheValueOncePerFrameAtTheFramesTimes) {
  GraphRun run(dir.write("g.yaml", std::string(kFaces) + R"(  times: {type: seq.range, params: {count: 4, start: 0, step: 1}}
  repeated: {type: seq.repeat, in: {value: neutral.mesh, like: times.values}}
)"), cache());
  const auto like = value_cast<Sequence>(run.value("times", "values"));
  const auto frames = value_cast<Sequence>(run.value("repeated", "frames"));
  ASSERT_EQ(frames->size(), 4u);
  const Eigen::MatrixX3d one = positions_of(value_cast<Mesh>(run.value("neutral", "mesh"))->mesh);
  for (size_t f = 0; f < frames->size(); ++f) {
    EXPECT_EQ(frames->time_of(f), like->time_of(f));
    EXPECT_EQ(positions_of(frames->item<Mesh>(f)->mesh), one) << f;
  }
}

// image.pair: two pictures side by side, the gap white, as tall as the taller.
TEST_F(NodeTypes, ImagePairPutsTwoPicturesSideBySideWithAWhiteGap) {
  GraphRun run(dir.write("g.yaml", std::string(kFaces) + R"(  a: {type: render.mesh, in: {mesh: neutral.mesh}, params: {width: 60, height: 80}}
  b: {type: render.mesh, in: {mesh: smile.mesh}, params: {width: 50, height: 40}}
  pair: {type: image.pair, in: {left: a.image, right: b.image}, params: {gap: 6}}
)"), cache());
  const auto* a = dynamic_cast<const Image*>(run.value("a", "image").get());
  const auto* p = dynamic_cast<const Image*>(run.value("pair", "image").get());
  ASSERT_TRUE(a && p);
  EXPECT_EQ(p->width, 60 + 6 + 50);
  EXPECT_EQ(p->height, 80);
  for (int y = 0; y < p->height; y += 7)
    for (int x = 60; x < 66; ++x)
      for (int c = 0; c < p->channels; ++c) EXPECT_EQ(p->pixels[(size_t(y) * size_t(p->width) + size_t(x)) * size_t(p->channels) + size_t(c)], 255);
  for (int y = 0; y < a->height; y += 9)  // the left picture unchanged
    for (int x = 0; x < a->width; x += 5)
      EXPECT_EQ(p->pixels[(size_t(y) * size_t(p->width) + size_t(x)) * 3], a->pixels[(size_t(y) * size_t(a->width) + size_t(x)) * 3]);
}

// face.landmark_reference without ICT-FaceKit: the procedural face at the
// rows asked for, with all 68 landmarks.
TEST_F(NodeTypes, LandmarkReferenceWithoutIctIsTheProceduralFaceWithAll68Landmarks) {
  GraphRun run(dir.write("g.yaml", R"(nodes:
  ref: {type: face.landmark_reference, params: {rows: 40}}
)"), cache());
  const FaceModel& m = value_cast<FaceModelValue>(run.value("ref", "model"))->model;
  ASSERT_EQ(m.landmarks.size(), 68u);
  for (int v : m.landmarks) EXPECT_GE(v, 0);
  GraphRun bigger(dir.write("h.yaml", R"(nodes:
  ref: {type: face.landmark_reference, params: {rows: 60}}
)"), cache());
  EXPECT_GT(value_cast<FaceModelValue>(bigger.value("ref", "model"))->model.neutral.n_vertices(), m.neutral.n_vertices());
}

// mesh.region_wrinkles: a result that is its truth keeps all of the depth
// (kept 1) with no error in the regions that hold wrinkles.
TEST_F(NodeTypes, RegionWrinklesKeepsAllOfATruthItIs) {
  GraphRun run(dir.write("g.yaml", R"(nodes:
  model: {type: face.procedural}
  raise: {type: face.wrinkles, in: {model: model.model}, params: {expressions: [browInnerUp_L=1, browInnerUp_R=1, browOuterUp_L=1, browOuterUp_R=1]}}
  truths: {type: seq.repeat, in: {value: raise.coarse, like: raise_times.values}}
  raise_times: {type: seq.range, params: {count: 1}}
  same: {type: mesh.region_wrinkles, in: {meshes: truths.frames, truths: truths.frames, model: model.model}, params: {property: displacement}}
)"), cache());
  const auto* m = dynamic_cast<const Metrics*>(run.value("same", "metrics").get());
  ASSERT_TRUE(m);
  EXPECT_NEAR(*m->find("kept_forehead"), 1.0, 1e-12);
  EXPECT_NEAR(*m->find("rms_forehead"), 0.0, 1e-12);
  EXPECT_NEAR(*m->find("kept_wrinkled"), 1.0, 1e-12);
}

// mesh.split_pieces: a 4 × 4 sheet and a lone triangle far off: the face is
// the sheet (16 vertices, its file indices kept), the rest the triangle.
TEST_F(NodeTypes, SplitPiecesGivesTheLargerPieceAsTheFaceAndTheRestApart) {
  std::string obj;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) obj += "v " + std::to_string(j) + " " + std::to_string(i) + " 0\n";
  obj += "v 10 10 0\nv 11 10 0\nv 10 11 0\n";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int a = i * 4 + j + 1, b = a + 1, c = a + 4, d = c + 1;
      obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) + "\nf " + std::to_string(a) + " " +
             std::to_string(d) + " " + std::to_string(c) + "\n";
    }
  obj += "f 17 18 19\n";
  dir.write("two.obj", obj);
  GraphRun run(dir.write("g.yaml", R"(nodes:
  load: {type: mesh.load, params: {file: two.obj}}
  split: {type: mesh.split_pieces, in: {mesh: load.mesh, source_vertex: load.source_vertex}}
)"), cache());
  EXPECT_EQ(value_cast<Mesh>(run.value("split", "face"))->mesh.n_vertices(), 16u);
  EXPECT_EQ(value_cast<Mesh>(run.value("split", "pieces"))->mesh.n_vertices(), 3u);
  EXPECT_EQ(metric(run.value("split", "metrics"), "pieces"), 1.0);
  const auto source = value_cast<Vector>(run.value("split", "source_vertex"));
  ASSERT_EQ(source->value.size(), 16);
  for (Eigen::Index v = 0; v < 16; ++v) EXPECT_EQ(source->value[v], double(v));  // the sheet came first in the file
}

// mesh.export_gltf: three frames as one GLB, read back by mesh.load: the
// first frame's vertices, and a morph target per later frame whose offsets
// are that frame's motion.
TEST_F(NodeTypes, ExportGltfRoundTripsTheFramesAsMorphTargets) {
  GraphRun run(dir.write("g.yaml", std::string(kFaces) + R"(  anim:
    type: face.expression_animation
    in: {model: model.model}
    params: {keyframes: [neutral, mouthSmile_L=0.5+mouthSmile_R=0.5, mouthSmile_L=1+mouthSmile_R=1], hold: 1, transition: 0}
  frames: {type: face.instance, foreach: expression, in: {model: model.model, expression: anim.expressions}}
  glb: {type: mesh.export_gltf, in: {frames: frames.mesh}}
)"), cache());
  ASSERT_EQ(run.status("glb"), NodeStatus::Computed) << run.exec->results()[run.index("glb")].error;
  EXPECT_EQ(metric(run.value("glb", "metrics"), "gltf_frames"), 3.0);
  // Exported here by hand, as a run does, then loaded as a user would.
  const auto files = run.value("glb", "glb")->export_to(dir.path / "anim.glb");
  ASSERT_FALSE(files.empty());
  GraphRun back(dir.write("h.yaml", "nodes:\n  load: {type: mesh.load, params: {file: " + files.front().string() + "}}\n"), cache());
  const auto loaded = value_cast<Mesh>(back.value("load", "mesh"));
  const Eigen::MatrixX3d neutral = positions_of(value_cast<Mesh>(run.value("neutral", "mesh"))->mesh);
  const Eigen::MatrixX3d smile = positions_of(value_cast<Mesh>(run.value("smile", "mesh"))->mesh);
  ASSERT_EQ(loaded->mesh.n_vertices(), size_t(neutral.rows()));
  EXPECT_LT((positions_of(loaded->mesh) - neutral).cwiseAbs().maxCoeff(), 1e-5);  // float32 in the file
  ASSERT_EQ(loaded->vector_props.size(), 2u) << "a morph target per frame after the first";
  const auto last = loaded->vector_props.rbegin()->second;
  double worst = 0;
  for (auto v : loaded->mesh.vertices()) {
    const auto d = loaded->mesh.property(last, v);
    const Eigen::RowVector3d motion = smile.row(v.idx()) - neutral.row(v.idx());
    worst = std::max(worst, (Eigen::RowVector3d(d[0], d[1], d[2]) - motion).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-5);
}

// The bilinear chain on a subject of the model's own: bilinear.build over
// 12 people, bilinear.fit of one smiling (dense markers), then
// bilinear.reconstruct of the fit comes back close to the smile (far closer
// than the smile is to the same face at rest); bilinear.neutral_frame's frame
// reconstructs exactly as reconstruct's `expression: neutral` does; and
// capture.frame_mesh gives back the mesh the frame was made from.
TEST_F(NodeTypes, TheBilinearFitReconstructsTheFaceAndItsNeutralFrameIsTheNeutralExpression) {
  GraphRun run(dir.write("g.yaml", R"(nodes:
  model: {type: face.procedural, params: {rows: 40}}
  topology: {type: face.instance, in: {model: model.model}}
  people: {type: face.subjects, in: {model: model.model}, params: {count: 12, seed: 5}}
  bilinear: {type: bilinear.build, in: {model: model.model, identities: people.identities}, params: {k_id: 11, k_exp: 20, held_out: 0}}
  subject: {type: matrix.row, in: {matrix: people.identities}, params: {row: 3}}
  rest: {type: face.instance, in: {model: model.model, identity: subject.vector}}
  smile: {type: face.instance, in: {model: model.model, identity: subject.vector}, params: {expressions: [mouthSmile_L=1, mouthSmile_R=1]}}
  frame: {type: capture.frame_from_mesh, in: {mesh: smile.mesh}}
  back: {type: capture.frame_mesh, in: {frame: frame.frame, topology: topology.mesh}}
  fitted: {type: bilinear.fit, in: {bilinear: bilinear.bilinear, frame: frame.frame}, params: {identity: frame, markers: dense}}
  face: {type: bilinear.reconstruct, in: {bilinear: bilinear.bilinear, frame: fitted.frame, topology: topology.mesh}}
  its_neutral: {type: bilinear.reconstruct, in: {bilinear: bilinear.bilinear, frame: fitted.frame, topology: topology.mesh}, params: {expression: neutral}}
  neutral_frame: {type: bilinear.neutral_frame, in: {bilinear: bilinear.bilinear, frame: fitted.frame}}
  from_neutral_frame: {type: bilinear.reconstruct, in: {bilinear: bilinear.bilinear, frame: neutral_frame.frame, topology: topology.mesh}}
  fit_error: {type: mesh.distance, in: {mesh: face.mesh, truth: smile.mesh, rest: rest.mesh}}
)"), cache());
  const auto positions = [&](const char* id) { return positions_of(value_cast<Mesh>(run.value(id, "mesh"))->mesh); };
  EXPECT_EQ(positions("back"), positions("smile"));
  EXPECT_LT(metric(run.value("fit_error", "metrics"), "relative"), 0.2);  // of the smile's own motion
  EXPECT_LT((positions("from_neutral_frame") - positions("its_neutral")).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((positions("its_neutral") - positions("face")).rowwise().norm().maxCoeff(), 0.1);  // it is the neutral, not the smile
}

// wrinkles.realism is linear in the displacement: the same skin with its
// furrows and fine detail twice as deep (face.wrinkles' depth and
// fine_detail doubled) measures twice the RMS in every region; no
// displacement measures 0.
TEST_F(NodeTypes, RealismMeasuresTwiceTheDepthAsTwiceTheRmsAndNoneAsZero) {
  GraphRun run(dir.write("g.yaml", R"(nodes:
  model: {type: face.procedural, params: {rows: 60}}
  one: {type: seq.range, params: {count: 1}}
  raise: {type: face.wrinkles, in: {model: model.model}, params: {expressions: [browInnerUp_L=1, browInnerUp_R=1], depth: 0.12, fine_detail: 0.02}}
  deeper: {type: face.wrinkles, in: {model: model.model}, params: {expressions: [browInnerUp_L=1, browInnerUp_R=1], depth: 0.24, fine_detail: 0.04}}
  flat: {type: face.wrinkles, in: {model: model.model}, params: {expressions: [browInnerUp_L=1, browInnerUp_R=1], depth: 0, fine_detail: 0}}
  a: {type: seq.repeat, in: {value: raise.coarse, like: one.values}}
  b: {type: seq.repeat, in: {value: deeper.coarse, like: one.values}}
  c: {type: seq.repeat, in: {value: flat.coarse, like: one.values}}
  ab: {type: seq.concat, in: {first: a.frames, second: b.frames}}
  abc: {type: seq.concat, in: {first: ab.frames, second: c.frames}}
  realism: {type: wrinkles.realism, in: {model: model.model, meshes: abc.frames}, params: {labels: [raise, deeper, flat]}}
)"), cache());
  const auto* m = dynamic_cast<const Metrics*>(run.value("realism", "metrics").get());
  ASSERT_TRUE(m);
  int regions = 0;
  for (const auto& [name, value] : m->values) {
    if (name.rfind("raise_", 0) != 0 || name.find("_rms_mm") == std::string::npos) continue;
    const std::string region = name.substr(6);
    ASSERT_TRUE(m->find("deeper_" + region) && m->find("flat_" + region)) << region;
    EXPECT_GT(value, 0) << region;
    EXPECT_NEAR(*m->find("deeper_" + region), 2 * value, 1e-9 * value + 1e-12) << region;
    EXPECT_EQ(*m->find("flat_" + region), 0.0) << region;
    ++regions;
  }
  EXPECT_GE(regions, 10);  // forehead, glabella, crow's feet, ..., the whole face
}

// A small synthetic capture of three people, ingested: capture.split_subjects
// holds the last one out whole (no subject on both sides, every frame on one);
// bilinear.fit_identity gives every frame of a subject one identity and
// different people different ones; tensor.from_frame's map, sampled back at
// the vertices, keeps the frame's displacement (its round trip).
TEST_F(NodeTypes, ACaptureSplitsBySubjectFitsOneIdentityEachAndTensorizesItsFrames) {
  GraphRun run(dir.write("g.yaml", R"(nodes:
  model: {type: face.procedural, params: {rows: 40}}
  people: {type: face.subjects, in: {model: model.model}, params: {count: 3, seed: 2}}
  capture: {type: capture.synthesize, in: {model: model.model, identities: people.identities, ages: people.ages},
            params: {seconds: 1, fps: 10, video_width: 32, video_height: 40}}
  ingest: {type: capture.ingest, in: {captures: capture.captures}, params: {fps: 5, thumbnail_width: 0}}
  split: {type: capture.split_subjects, in: {frames: ingest.frames}, params: {held_out: 1}}
  model_people: {type: face.subjects, in: {model: model.model}, params: {count: 10, seed: 3}}
  bilinear: {type: bilinear.build, in: {model: model.model, identities: model_people.identities}, params: {k_id: 9, k_exp: 20, held_out: 0}}
  identities: {type: bilinear.fit_identity, in: {bilinear: bilinear.bilinear, frames: ingest.frames}}
  maps: {type: tensor.from_frame, foreach: frame, in: {frame: ingest.frames, topology: ingest.topology}, params: {size: 64}}
)"), cache());
  const auto frames = value_cast<Sequence>(run.value("ingest", "frames"));
  const auto captured = value_cast<Sequence>(run.value("split", "captured_frames"));
  const auto held = value_cast<Sequence>(run.value("split", "held_out_frames"));
  ASSERT_GT(frames->size(), 6u);
  EXPECT_EQ(captured->size() + held->size(), frames->size());
  std::set<std::string> in_captured, in_held;
  for (size_t i = 0; i < captured->size(); ++i) in_captured.insert(captured->item<FaceFrameValue>(i)->frame.subject);
  for (size_t i = 0; i < held->size(); ++i) in_held.insert(held->item<FaceFrameValue>(i)->frame.subject);
  EXPECT_EQ(in_captured.size(), 2u);
  ASSERT_EQ(in_held.size(), 1u);
  EXPECT_FALSE(in_captured.count(*in_held.begin()));

  const auto fitted = value_cast<Sequence>(run.value("identities", "frames"));
  ASSERT_EQ(fitted->size(), frames->size());
  std::map<std::string, Eigen::VectorXd> identity_of;
  for (size_t i = 0; i < fitted->size(); ++i) {
    const auto f = fitted->item<FaceFrameValue>(i);
    auto [it, first] = identity_of.emplace(f->frame.subject, f->fit_identity);
    if (!first) EXPECT_EQ(f->fit_identity, it->second) << "frame " << i << " of " << f->frame.subject;
  }
  ASSERT_EQ(identity_of.size(), 3u);
  for (auto a = identity_of.begin(); a != identity_of.end(); ++a)
    for (auto b = std::next(a); b != identity_of.end(); ++b) EXPECT_GT((a->second - b->second).norm(), 1e-3) << a->first << " " << b->first;

  const auto map_metrics = value_cast<Sequence>(run.value("maps", "metrics"));
  for (size_t i = 0; i < map_metrics->size(); ++i) {
    const auto m = map_metrics->item<Metrics>(i);
    ASSERT_TRUE(m && m->find("tensor_roundtrip_kept") && m->find("displacement_rms")) << i;
    EXPECT_GT(*m->find("displacement_rms"), 0) << i;
    EXPECT_NEAR(*m->find("tensor_roundtrip_kept"), 1.0, 0.05) << i;
  }
}

// map.animated_wrinkles on an animation that is two wrinkled expressions held
// for two frames each (brow raise, brow raise, smile, smile): two keys explain
// every frame exactly, so it stops at two whatever `keys` allows, each frame's
// weight is 1 on its own expression's key and 0 on the other, and the keys'
// own blend reproduces the frames (the maps only resample them).
TEST_F(NodeTypes, AnimatedWrinklesNeedsTwoKeysForTwoHeldExpressionsAndWeighsEachFrameOneOnItsOwn) {
  GraphRun run(dir.write("g.yaml", R"(nodes:
  model: {type: face.procedural, params: {rows: 40}}
  brow: {type: face.wrinkles, in: {model: model.model}, params: {expressions: [browInnerUp_L=1, browInnerUp_R=1, browOuterUp_L=1, browOuterUp_R=1]}}
  smile: {type: face.wrinkles, in: {model: model.model}, params: {expressions: [mouthSmile_L=1, mouthSmile_R=1]}}
  two: {type: seq.range, params: {count: 2}}
  brows: {type: seq.repeat, in: {value: brow.coarse, like: two.values}}
  smiles: {type: seq.repeat, in: {value: smile.coarse, like: two.values}}
  frames: {type: seq.concat, in: {first: brows.frames, second: smiles.frames}}
  keys: {type: map.animated_wrinkles, in: {frames: frames.frames}, params: {property: displacement, size: 64, keys: 6, tolerance: 0}}
)"), cache());
  EXPECT_EQ(metric(run.value("keys", "metrics"), "wrinkle_maps_keys"), 2);
  EXPECT_LT(metric(run.value("keys", "metrics"), "wrinkle_maps_keys_relative"), 1e-9);
  EXPECT_LT(metric(run.value("keys", "metrics"), "wrinkle_maps_relative"), 0.2);
  EXPECT_EQ(value_cast<Sequence>(run.value("keys", "displacement"))->size(), 2u);
  EXPECT_EQ(value_cast<Sequence>(run.value("keys", "normals"))->size(), 2u);
  const auto weights = value_cast<Table>(run.value("keys", "weights"));
  ASSERT_EQ(weights->columns.size(), 4u);  // frame, time, two keys
  ASSERT_EQ(weights->rows.size(), 4u);
  // Each key is one of the frames: frames 0-1 are one expression, 2-3 the other.
  const int key0 = std::stoi(weights->columns[2].substr(4)), key1 = std::stoi(weights->columns[3].substr(4));
  EXPECT_NE(key0 < 2, key1 < 2) << "the keys are frames " << key0 << " and " << key1;
  for (size_t f = 0; f < 4; ++f) {
    const bool brow_frame = f < 2;
    for (size_t k = 0; k < 2; ++k) {
      const int key = k == 0 ? key0 : key1;
      EXPECT_NEAR(std::get<double>(weights->rows[f][2 + k]), (key < 2) == brow_frame ? 1.0 : 0.0, 1e-9) << "frame " << f << " key " << key;
    }
  }
}

namespace {

// A small learned pipeline: a synthetic capture of three people, fitted, its
// frames' wrinkle maps (32 x 32); a VAE and a WEN trained on them briefly,
// the WEN's prediction for every frame, samples, a latent grid and Table 1.
const char* kLearned = R"(nodes:
  model: {type: face.procedural, params: {rows: 40}}
  people: {type: face.subjects, in: {model: model.model}, params: {count: 3, seed: 2}}
  capture: {type: capture.synthesize, in: {model: model.model, identities: people.identities, ages: people.ages},
            params: {seconds: 1, fps: 10, video_width: 32, video_height: 40}}
  ingest: {type: capture.ingest, in: {captures: capture.captures}, params: {fps: 5, thumbnail_width: 0}}
  model_people: {type: face.subjects, in: {model: model.model}, params: {count: 10, seed: 3}}
  bilinear: {type: bilinear.build, in: {model: model.model, identities: model_people.identities}, params: {k_id: 9, k_exp: 20, held_out: 0}}
  identities: {type: bilinear.fit_identity, in: {bilinear: bilinear.bilinear, frames: ingest.frames}}
  fitted: {type: bilinear.fit, foreach: frame, in: {bilinear: bilinear.bilinear, frame: identities.frames}}
  maps: {type: tensor.from_frame, foreach: frame, in: {frame: fitted.frame, topology: ingest.topology}, params: {size: 32}}
  vae: {type: vae.train, in: {maps: maps.map}, params: {epochs: 3, batch: 4, latent: 8, base_channels: 4, max_channels: 16}}
  wen: {type: wen.train, in: {vae: vae.model, frames: fitted.frame, maps: maps.map},
        params: {epochs: 40, batch: 4, hidden: 32, layers: 2, dropout: 0, identity_noise: 0, age_input: off}}
  predict: {type: wen.predict, foreach: frame, in: {vae: vae.model, wen: wen.model, frame: fitted.frame}}
  first: {type: seq.item, in: {frames: fitted.frame}, params: {index: 0}}
  samples: {type: wen.sample, in: {vae: vae.model, wen: wen.model, frame: first.item}, params: {count: 4, sigma: 0.5, seed: 7}}
  still: {type: wen.sample, in: {vae: vae.model, wen: wen.model, frame: first.item}, params: {count: 3, sigma: 0}}
  grid: {type: wen.interpolate, in: {vae: vae.model, wen: wen.model, frames: fitted.frame},
         params: {grid: 3, identity_frames: [0, -1], expression_frames: [0, -1]}}
  eval: {type: eval.wrinkles, in: {vae: vae.model, wen: wen.model, maps: maps.map, frames: fitted.frame, topology: ingest.topology}}
)";

double largest_difference(const FloatMap& a, const FloatMap& b) {
  if (a.data.size() != b.data.size()) return 1e30;
  double d = 0;
  for (size_t i = 0; i < a.data.size(); ++i) d = std::max(d, double(std::abs(a.data[i] - b.data[i])));
  return d;
}

}  // namespace

// wen.train, wen.sample, wen.interpolate and eval.wrinkles on the small
// learned pipeline, each against what another node or the maps themselves say:
// - wen.train runs its epochs and its loss falls;
// - wen.sample's first map is wen.predict's for that frame, its others differ
//   from it, and with sigma 0 every map is the first;
// - wen.interpolate's corners (first identity and expression, last identity
//   and expression) are wen.predict's maps for the first and last frames;
// - eval.wrinkles' WEN maps are wen.predict's, its error maps |prediction -
//   truth| texel by texel, and the zero map's mean error the truth's mean |value|.
TEST_F(NodeTypes, TheWenTrainsAndItsSamplesGridAndEvaluationAgreeWithItsPredictions) {
  FURROW_SKIP_WITHOUT_LEARNING();
  GraphRun run(dir.write("g.yaml", kLearned), cache());
  for (auto& r : run.exec->results()) ASSERT_EQ(r.status, NodeStatus::Computed) << r.error;
  EXPECT_EQ(metric(run.value("wen", "metrics"), "wen_epochs"), 40);
  const auto history = value_cast<Table>(run.value("wen", "history"));
  ASSERT_EQ(history->rows.size(), 40u);
  EXPECT_LT(std::get<double>(history->rows.back()[1]), 0.5 * std::get<double>(history->rows.front()[1]));

  const auto predicted = value_cast<Sequence>(run.value("predict", "map"));
  const auto truth = value_cast<Sequence>(run.value("maps", "map"));
  ASSERT_GT(predicted->size(), 6u);
  const size_t last = predicted->size() - 1;
  const auto samples = value_cast<Sequence>(run.value("samples", "maps"));
  ASSERT_EQ(samples->size(), 4u);
  EXPECT_LT(largest_difference(*samples->item<FloatMap>(0), *predicted->item<FloatMap>(0)), 1e-6);
  for (size_t i = 1; i < 4; ++i) EXPECT_GT(largest_difference(*samples->item<FloatMap>(i), *samples->item<FloatMap>(0)), 1e-4) << i;
  const auto still = value_cast<Sequence>(run.value("still", "maps"));
  ASSERT_EQ(still->size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_LT(largest_difference(*still->item<FloatMap>(i), *predicted->item<FloatMap>(0)), 1e-6) << i;

  const auto grid = value_cast<Sequence>(run.value("grid", "maps"));
  ASSERT_EQ(grid->size(), 9u);
  EXPECT_LT(largest_difference(*grid->item<FloatMap>(0), *predicted->item<FloatMap>(0)), 1e-5);
  EXPECT_LT(largest_difference(*grid->item<FloatMap>(8), *predicted->item<FloatMap>(last)), 1e-5);
  EXPECT_GT(largest_difference(*grid->item<FloatMap>(0), *grid->item<FloatMap>(8)), 1e-4);

  const auto wen_maps = value_cast<Sequence>(run.value("eval", "wen_maps"));
  const auto wen_errors = value_cast<Sequence>(run.value("eval", "wen_errors"));
  ASSERT_EQ(wen_maps->size(), truth->size());
  double truth_sum = 0, texels = 0;
  for (size_t i = 0; i < truth->size(); ++i) {
    // Held: a sequence's frames may be read from the cache one at a time.
    const auto truth_i = truth->item<FloatMap>(i), wen_i = wen_maps->item<FloatMap>(i), error_i = wen_errors->item<FloatMap>(i);
    const FloatMap &t = *truth_i, &w = *wen_i, &e = *error_i;
    EXPECT_LT(largest_difference(w, *predicted->item<FloatMap>(i)), 1e-5) << "frame " << i;
    for (int y = 0; y < t.height; ++y)
      for (int x = 0; x < t.width; ++x) {
        if (!t.valid(y, x)) continue;
        EXPECT_NEAR(e.at(y, x), std::abs(w.at(y, x) - t.at(y, x)), 1e-5) << "frame " << i << " texel " << y << "," << x;
        truth_sum += std::abs(t.at(y, x)), texels += 1;
      }
  }
  ASSERT_GT(texels, 0);
  EXPECT_NEAR(metric(run.value("eval", "baseline_metrics"), "mean"), truth_sum / texels, 1e-6 * truth_sum / texels);
}

// mesh.displace (docs/writing-nodes.md's worked example): every vertex moves
// by |scale x property| (the normals are unit length), and displacing by the
// property with scale 1 and with scale -1 leaves the mesh in the middle.
TEST_F(NodeTypes, MeshDisplaceMovesEachVertexByItsPropertyTimesTheScale) {
  GraphRun run(dir.write("g.yaml", R"(nodes:
  model: {type: face.procedural, params: {rows: 40}}
  smile: {type: face.wrinkles, in: {model: model.model}, params: {expressions: [mouthSmile_L=1, mouthSmile_R=1]}}
  out: {type: mesh.displace, in: {mesh: smile.coarse}, params: {scale: 3}}
  back: {type: mesh.displace, in: {mesh: smile.coarse}, params: {scale: -3}}
)"), cache());
  const auto coarse = value_cast<Mesh>(run.value("smile", "coarse"));
  const Eigen::MatrixX3d a = positions_of(coarse->mesh);
  const Eigen::MatrixX3d up = positions_of(value_cast<Mesh>(run.value("out", "mesh"))->mesh);
  const Eigen::MatrixX3d down = positions_of(value_cast<Mesh>(run.value("back", "mesh"))->mesh);
  const Eigen::VectorXd d = scalar_property(*coarse, "displacement");
  ASSERT_GT(d.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(((up - a).rowwise().norm() - 3 * d.cwiseAbs()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((up + down - 2 * a).cwiseAbs().maxCoeff(), 1e-9);
}
