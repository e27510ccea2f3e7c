// Value types: content hashing, versioned serialization round trips, exports.
#include <gtest/gtest.h>

#include "base/io/npy.h"
#include "graph/api/registry.h"
#include "nodes/adapters/builtin_module.h"
#include "graph/api/types/basic.h"
#include "nodes/values/float_map.h"
#include "graph/api/types/matrix.h"
#include "nodes/values/mesh.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "test_meshes.h"
#include "test_support.h"

using namespace furrow;

namespace {
ValuePtr round_trip(const Value& v) {
  BinaryWriter w;
  v.serialize(w);
  BinaryReader r(w.data());
  auto& reg = builtin_registry();
  ValuePtr back = reg.deserialize(v.type_name(), reg.value_type_version(v.type_name()), r);
  EXPECT_TRUE(r.at_end());
  return back;
}

}  // namespace

TEST(Hash, LengthPrefixingSeparatesFields) {
  Hasher a, b;
  a.add("ab").add("c");
  b.add("a").add("bc");
  EXPECT_NE(a.digest(), b.digest());
  Hasher z1, z2;
  z1.add(0.0);
  z2.add(-0.0);
  EXPECT_EQ(z1.digest(), z2.digest());
  Key k = a.digest();
  EXPECT_EQ(Key::from_hex(k.hex()), k);
  EXPECT_THROW(Key::from_hex("xyz"), std::invalid_argument);
}

TEST(Values, ScalarsStringsMatricesRoundTrip) {
  Scalar s(3.25);
  EXPECT_EQ(value_cast<Scalar>(round_trip(s))->value, 3.25);
  String str("wrinkles");
  EXPECT_EQ(value_cast<String>(round_trip(str))->value, "wrinkles");
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  Matrix mat(m);
  auto back = value_cast<Matrix>(round_trip(mat));
  EXPECT_EQ(back->value, m);
  EXPECT_EQ(back->content_key(), mat.content_key());
  Matrix other(m * 2);
  EXPECT_NE(other.content_key(), mat.content_key());
}

TEST(Values, FloatMapRoundTripWithMask) {
  FloatMap fm(4, 5, 2);
  for (size_t i = 0; i < fm.data.size(); ++i) fm.data[i] = float(i) * 0.5f - 3;
  fm.mask.assign(20, 1);
  fm.mask[7] = 0;
  auto back = value_cast<FloatMap>(round_trip(fm));
  EXPECT_EQ(back->data, fm.data);
  EXPECT_EQ(back->mask, fm.mask);
  EXPECT_EQ(back->content_key(), fm.content_key());
  EXPECT_FALSE(back->valid(1, 2));
}

TEST(Values, MeshRoundTripKeepsSeamsAndProperties) {
  auto m = test::two_triangles_with_seam();
  auto back = value_cast<Mesh>(round_trip(*m));
  ASSERT_EQ(back->mesh.n_vertices(), 4u);
  ASSERT_EQ(back->mesh.n_faces(), 2u);
  ASSERT_TRUE(back->has_uvs());
  std::vector<double> uv1, uv2;
  for (auto f : m->mesh.faces())
    for (auto h : m->mesh.fh_range(f)) uv1.push_back(m->mesh.texcoord2D(h)[0]);
  for (auto f : back->mesh.faces())
    for (auto h : back->mesh.fh_range(f)) uv2.push_back(back->mesh.texcoord2D(h)[0]);
  EXPECT_EQ(uv1, uv2);
  auto h = back->scalar_props.at("displacement");
  EXPECT_DOUBLE_EQ(back->mesh.property(h, TriMesh::VertexHandle(3)), 0.03);
  auto vh = back->vector_props.at("offset");
  EXPECT_EQ(back->mesh.property(vh, TriMesh::VertexHandle(2)), OpenMesh::Vec3d(2, -2, 2));
  EXPECT_EQ(back->content_key(), m->content_key());
}

TEST(Values, SequenceMetricsAndTableRoundTrip) {
  Sequence seq("scalar", {std::make_shared<Scalar>(1), std::make_shared<Scalar>(2)}, {0.0, 0.1});
  auto sb = value_cast<Sequence>(round_trip(seq));
  ASSERT_EQ(sb->size(), 2u);
  EXPECT_EQ(sb->item<Scalar>(1)->value, 2);
  EXPECT_EQ(sb->times, seq.times);
  EXPECT_EQ(sb->type_name(), "seq<scalar>");

  Metrics m;
  m.set("rms", 0.5);
  m.set("frames", 10);
  auto mb = value_cast<Metrics>(round_trip(m));
  EXPECT_EQ(mb->values, m.values);

  Table t;
  t.columns = {"model", "mean"};
  t.rows = {{std::string("VAE"), 5.43}, {std::string("WEN"), 5.81}};
  auto tb = value_cast<Table>(round_trip(t));
  EXPECT_EQ(tb->to_csv(), t.to_csv());
  EXPECT_NE(t.to_markdown().find("| VAE | 5.43 |"), std::string::npos);
}

TEST(Values, TruncatedPayloadThrowsCorruptData) {
  FloatMap fm(8, 8, 1, 1.f);
  BinaryWriter w;
  fm.serialize(w);
  std::string cut = w.data().substr(0, w.data().size() / 2);
  BinaryReader r(cut);
  EXPECT_THROW(builtin_registry().deserialize("float_map", 1, r), CorruptData);
}

TEST(Values, ExportsWriteReadableFiles) {
  test::TempDir dir;
  FloatMap fm(3, 4, 1);
  for (size_t i = 0; i < fm.data.size(); ++i) fm.data[i] = float(i) - 5;
  auto files = fm.export_to(dir.path / "map");
  ASSERT_EQ(files.size(), 3u);  // .npy, .exr and .png
  auto arr = read_npy(dir.path / "map.npy");
  EXPECT_EQ(arr.shape, (std::vector<size_t>{3, 4}));
  EXPECT_EQ(arr.data[11], 6.0);
  EXPECT_TRUE(std::filesystem::file_size(dir.path / "map.png") > 0);

  auto mesh = test::two_triangles_with_seam();
  mesh->export_to(dir.path / "m");
  std::string obj = test::read_text(dir.path / "m.obj");
  EXPECT_NE(obj.find("f 1/1 2/2 3/3"), std::string::npos);
  EXPECT_NE(obj.find("vt "), std::string::npos);

  Metrics m;
  m.set("a", 1.5);
  m.export_to(dir.path / "m");
  EXPECT_NE(test::read_text(dir.path / "m.json").find("\"a\": 1.5"), std::string::npos);
  EXPECT_THROW(fm.export_to(dir.path / "x.jpg"), std::runtime_error);
}

// A sequence exports one file per frame into a folder; an extension on the
// name picks the frames' format (`file: faces.ply`: faces/000000.ply, with
// the per-vertex properties PLY carries).
TEST(Values, SequenceExportTakesTheFramesFormatFromTheName) {
  test::TempDir dir;
  Sequence seq;
  seq.elem_type = "mesh";
  seq.push_back(test::two_triangles_with_seam());
  seq.push_back(test::two_triangles_with_seam());
  auto files = seq.export_to(dir.path / "faces.ply");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[1], dir.path / "faces" / "000001.ply");
  EXPECT_EQ(test::read_text(files[0]).substr(0, 3), "ply");
  files = seq.export_to(dir.path / "plain");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0], dir.path / "plain" / "000000.obj");
  EXPECT_THROW(seq.export_to(dir.path / "faces.jpg"), std::runtime_error);
}
