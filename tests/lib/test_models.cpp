// Consistency of the model tables against the facts in ALGORITHM.md §1 and §7.
#include <gtest/gtest.h>

#include <set>

#include "pose/net/model_presets.h"
#include "pose/models.h"
#include "pose/parse/parse.h"

namespace pose {
namespace {

TEST(Models, TablesAreConsistent) {
  ASSERT_EQ(all_models().size(), 3u);
  for (const ModelDef *m : all_models()) {
    SCOPED_TRACE(std::string(m->name));
    EXPECT_EQ(&model_def(m->type), m);
    const OutputLayout &lay = m->layout;
    EXPECT_EQ(lay.num_pafs, 2 * static_cast<int>(m->limbs.size()));
    EXPECT_EQ(lay.heatmap_offset, 0);
    EXPECT_EQ(lay.background, m->num_parts());
    EXPECT_EQ(lay.paf_offset, m->num_parts() + 1);
    EXPECT_EQ(lay.num_channels, lay.paf_offset + lay.num_pafs);
    std::multiset<int> channels;
    std::set<std::pair<int, int>> pairs;
    for (const LimbDef &l : m->limbs) {
      EXPECT_GE(l.part_a, 0);
      EXPECT_LT(l.part_a, m->num_parts());
      EXPECT_GE(l.part_b, 0);
      EXPECT_LT(l.part_b, m->num_parts());
      EXPECT_NE(l.part_a, l.part_b);
      EXPECT_TRUE(pairs.insert({l.part_a, l.part_b}).second) << "duplicate pair";
      channels.insert(l.paf_x);
      channels.insert(l.paf_y);
    }
    // Every PAF channel used exactly once.
    for (int c = 0; c < lay.num_pafs; ++c) EXPECT_EQ(channels.count(c), 1u) << "PAF channel " << c;
    EXPECT_EQ(static_cast<int>(channels.size()), lay.num_pafs);
    // Render pairs: the non-redundant limbs, one colour each; one colour per part.
    size_t non_redundant = 0;
    for (const LimbDef &l : m->limbs) non_redundant += l.redundant ? 0 : 1;
    EXPECT_EQ(m->render_pairs.size(), non_redundant);
    EXPECT_EQ(m->render_pair_colours.size(), m->render_pairs.size());
    EXPECT_EQ(static_cast<int>(m->part_colours.size()), m->num_parts());
    // Every part is reachable through a non-redundant limb (a tree spanning all parts).
    std::set<int> touched;
    for (const auto &rp : m->render_pairs) touched.insert({rp[0], rp[1]});
    EXPECT_EQ(static_cast<int>(touched.size()), m->num_parts());
    EXPECT_EQ(m->render_pairs.size(), static_cast<size_t>(m->num_parts() - 1))
        << "render pairs form a tree";
  }
}

TEST(Models, KnownFacts) {
  const ModelDef &coco = model_def(ModelType::kCoco18);
  EXPECT_EQ(coco.num_parts(), 18);
  EXPECT_EQ(coco.layout.num_channels, 57);
  EXPECT_EQ(coco.limbs.size(), 19u);
  EXPECT_EQ(coco.part_names[1], "Neck");
  EXPECT_EQ(coco.part_names[17], "LEar");
  // Neck-RShoulder uses PAF 12,13; shoulder-ear pairs are redundant.
  EXPECT_EQ(coco.limbs[0].part_a, 1);
  EXPECT_EQ(coco.limbs[0].part_b, 2);
  EXPECT_EQ(coco.limbs[0].paf_x, 12);
  EXPECT_EQ(coco.limbs[0].paf_y, 13);
  EXPECT_TRUE(coco.limbs[17].redundant);
  EXPECT_EQ(coco.limbs[17].part_a, 2);
  EXPECT_EQ(coco.limbs[17].part_b, 16);
  EXPECT_TRUE(coco.limbs[18].redundant);
  EXPECT_EQ(coco.render_pairs.size(), 17u);
  EXPECT_EQ(coco.part_colours[0].r, 255);
  EXPECT_EQ(coco.part_colours[0].b, 85);
  // Limb colour = colour of its second part (OpenPose's CPU renderer): 1-2 -> RShoulder.
  EXPECT_EQ(coco.render_pair_colours[0].g, 85);

  const ModelDef &b25 = model_def(ModelType::kBody25);
  EXPECT_EQ(b25.num_parts(), 25);
  EXPECT_EQ(b25.layout.num_channels, 78);
  EXPECT_EQ(b25.part_names[8], "MidHip");
  EXPECT_EQ(b25.part_names[24], "RHeel");
  EXPECT_EQ(b25.limbs.size(), 26u);
  EXPECT_TRUE(b25.limbs[18].redundant);
  EXPECT_TRUE(b25.limbs[19].redundant);
  EXPECT_EQ(b25.render_pairs.size(), 24u);
  EXPECT_EQ(b25.limbs[8].paf_x, 2);  // 9-10 uses PAF 2,3

  const ModelDef &mpi = model_def(ModelType::kMpi15);
  EXPECT_EQ(mpi.num_parts(), 15);
  EXPECT_EQ(mpi.layout.num_channels, 44);
  EXPECT_EQ(mpi.part_names[14], "Chest");
  EXPECT_EQ(mpi.limbs.size(), 14u);
  EXPECT_FLOAT_EQ(mpi.defaults.peak_threshold, 0.6f);
  EXPECT_FLOAT_EQ(mpi.defaults.paf_threshold, 0.01f);
}

TEST(Models, Lookups) {
  EXPECT_EQ(model_type_from_channels(57), ModelType::kCoco18);
  EXPECT_EQ(model_type_from_channels(78), ModelType::kBody25);
  EXPECT_EQ(model_type_from_channels(44), ModelType::kMpi15);
  EXPECT_FALSE(model_type_from_channels(19).has_value());
  EXPECT_EQ(model_type_from_name("coco-18"), ModelType::kCoco18);
  EXPECT_EQ(model_type_from_name("coco"), ModelType::kCoco18);
  EXPECT_EQ(model_type_from_name("body-25"), ModelType::kBody25);
  EXPECT_EQ(model_type_from_name("body25"), ModelType::kBody25);
  EXPECT_EQ(model_type_from_name("mpi-15"), ModelType::kMpi15);
  EXPECT_EQ(model_type_from_name("mpi"), ModelType::kMpi15);
  EXPECT_FALSE(model_type_from_name("hand-21").has_value());
  EXPECT_FALSE(model_type_from_name("").has_value());
}

// COCO-18's defaults are the ones measured best on the shipped models with
// gst-pose-eval (docs/ACCURACY.md): pooled AP 0.185 against 0.159 with
// OpenPose's values. A change here must come with a new measurement there and
// a new constant in tests/eval/test_gst_pose_eval.cpp.
TEST(Models, DefaultParams) {
  const ParseParams coco = ParseParams::defaults_for(ModelType::kCoco18);
  EXPECT_FLOAT_EQ(coco.peak_threshold, 0.02f);
  EXPECT_FLOAT_EQ(coco.paf_threshold, 0.01f);
  EXPECT_FLOAT_EQ(coco.min_above_fraction, 0.75f);
  EXPECT_EQ(coco.min_parts, 3);
  EXPECT_FLOAT_EQ(coco.min_score, 0.4f);
  EXPECT_EQ(coco.refine_radius, 2);
  EXPECT_EQ(coco.max_people, 0);
  EXPECT_EQ(coco.max_peaks_per_part, 127);
  // BODY_25 and MPI-15 keep OpenPose's values: nothing here can measure them.
  const ParseParams b25 = ParseParams::defaults_for(ModelType::kBody25);
  EXPECT_FLOAT_EQ(b25.peak_threshold, 0.05f);
  EXPECT_FLOAT_EQ(b25.paf_threshold, 0.05f);
  EXPECT_FLOAT_EQ(b25.min_above_fraction, 0.95f);
  EXPECT_EQ(b25.refine_radius, 1);
  const ParseParams mpi = ParseParams::defaults_for(ModelType::kMpi15);
  EXPECT_FLOAT_EQ(mpi.peak_threshold, 0.6f);
  EXPECT_FLOAT_EQ(mpi.paf_threshold, 0.01f);
  EXPECT_EQ(mpi.refine_radius, 1);
}

// posepaf's `model` names: unique, each alias lands on a preset, and the
// files are where scripts/fetch-model.sh puts them.
TEST(ModelPresets, NamesAndAliasesResolve) {
  std::set<std::string_view> names;
  for (const ModelPreset &p : model_presets()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_EQ(resolve_model_alias(p.name), p.name);
    EXPECT_FALSE(p.relative_path.empty());
    EXPECT_FALSE(p.description.empty());
  }
  // posepaf's enum puts the aliases right after custom, default first.
  const std::vector<std::string_view> want = {"default", "fast", "accurate"};
  EXPECT_EQ(model_alias_names(), want);
  for (const char *alias : {"default", "fast", "accurate"}) {
    const auto p = find_model_preset(alias);
    ASSERT_TRUE(p) << alias;
    EXPECT_TRUE(names.count(p->name)) << alias;
  }
  EXPECT_EQ(default_model_preset().name, find_model_preset("default")->name);
  // The presets as chosen by measurement (docs/ACCURACY.md, "Presets"): the
  // default is Lightweight OpenPose (INT8), fast the mobilenet (its AP was
  // the bar), accurate Lightweight OpenPose at 544 high and two scales.
  EXPECT_EQ(resolve_model_alias("default"), "lightweight-openpose");
  EXPECT_EQ(resolve_model_alias("fast"), "mobilenet-v2-small");
  EXPECT_EQ(resolve_model_alias("accurate"), "lightweight-openpose-multiscale");
  const auto accurate = find_model_preset("accurate");
  EXPECT_EQ(accurate->relative_path, default_model_preset().relative_path);
  EXPECT_EQ(accurate->net_height, 544);
  EXPECT_EQ(accurate->scale_number, 2);
  EXPECT_TRUE(accurate->emulate_quantization);
  EXPECT_FLOAT_EQ(accurate->parse.peak_threshold, 0.05f);
  // The others run at posepaf's own size.
  EXPECT_EQ(default_model_preset().net_height, 0);
  EXPECT_EQ(find_model_preset("fast")->scale_number, 0);
  // A model-file of the IR gets the single-scale preset (the first of its file).
  EXPECT_EQ(
      find_model_preset_for_file("/x/" + std::string(default_model_preset().relative_path))->name,
      "lightweight-openpose");
  EXPECT_EQ(default_model_preset().relative_path,
            "omz-human-pose-estimation-0001/FP16-INT8/human-pose-estimation-0001.xml");
  EXPECT_TRUE(default_model_preset().emulate_quantization);
  EXPECT_TRUE(default_model_preset().parse.any());
  EXPECT_FALSE(find_model_preset("mobilenet-v3"));
  EXPECT_TRUE(resolve_model_alias("").empty());
  // Only the 1.4 uint8 file needs its input quantisation ignored.
  EXPECT_TRUE(find_model_preset("mobilenet-v2-1.4-uint8")->tflite_real_input);
  EXPECT_FALSE(find_model_preset("mobilenet-v2-1.4")->tflite_real_input);
  EXPECT_EQ(find_model_preset("mobilenet-v2-small")->relative_path,
            "tf-pose-mobilenet-v2-small/graph_opt.pb");
}

TEST(ModelPresets, SearchDirsAndMissingFiles) {
  const auto dirs = model_search_dirs();
  ASSERT_GE(dirs.size(), 2u);
  EXPECT_TRUE(find_model_file("no-such-folder/no-such-model.tflite").empty());
}

}  // namespace
}  // namespace pose
