#include <gtest/gtest.h>

#include "glassfuse/errors.hpp"
#include "glassfuse/parameter_table.hpp"
#include "glassfuse/pipeline.hpp"

namespace glassfuse::test {
namespace {

std::string error_of(const PipelineParameters& base, const std::vector<ParameterAssignment>& batch) {
  try {
    apply_parameters(base, batch);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, PresetsAreThePapers) {
  const auto p1 = make_preset("preset1"), p2 = make_preset("preset2"), p3 = make_preset("preset3");
  EXPECT_FALSE(p1.sonar.enabled);
  EXPECT_TRUE(p2.sonar.enabled);
  EXPECT_TRUE(p3.sonar.enabled);
  EXPECT_DOUBLE_EQ(p2.circularity.threshold, 0.56);
  EXPECT_DOUBLE_EQ(p2.empty_space.threshold, 0.07);
  EXPECT_DOUBLE_EQ(p3.circularity.threshold, 0.5);
  EXPECT_DOUBLE_EQ(p3.empty_space.threshold, 0.3);
  EXPECT_DOUBLE_EQ(p3.sonar.margin_m, 0.1);
  EXPECT_EQ(p3.speckle.r_bright, 21);
  EXPECT_EQ(p3.speckle.r_in, 11);
  EXPECT_EQ(p3.speckle.r_out, 21);
  EXPECT_DOUBLE_EQ(p3.speckle.score_min, 0.3);
  EXPECT_DOUBLE_EQ(p3.speckle.score_max, 0.9);
  EXPECT_THROW(make_preset("preset4"), ParameterError);
}

TEST(Parameters, EveryDescriptorRoundTripsItsDefault) {
  const PipelineParameters defaults;
  for (const auto& d : pipeline_parameter_descriptors()) {
    const ParameterValue value = get_parameter(defaults, d.name);
    EXPECT_NO_THROW(check_value(d, value)) << d.name;
    EXPECT_FALSE(d.description.empty()) << d.name;
  }
  EXPECT_GE(pipeline_parameter_descriptors().size(), 30u);
}

TEST(Parameters, BatchIsAppliedWholeOrNotAtAll) {
  const PipelineParameters base;
  const auto changed = apply_parameters(base, {{"circularity.threshold", 0.6}, {"tracker.required_count", int64_t{3}}});
  EXPECT_DOUBLE_EQ(changed.circularity.threshold, 0.6);
  EXPECT_EQ(changed.tracker.required_count, 3);
  EXPECT_DOUBLE_EQ(base.circularity.threshold, 0.5);

  EXPECT_EQ(error_of(base, {{"circularity.threshold", 0.6}, {"speckle.r_in", int64_t{30}}}),
            "speckle.r_in: 30 must be < speckle.r_out (21)");
  EXPECT_EQ(error_of(base, {{"empty_space.threshold", 1.5}}), "empty_space.threshold: 1.5 is outside [0, 1]");
  EXPECT_EQ(error_of(base, {{"tracker.required_count", 1.5}}), "tracker.required_count: '1.5' is not an integer");
  EXPECT_EQ(error_of(base, {{"sonar.enabled", std::string("yes")}}), "sonar.enabled: 'yes' is not a bool");
  EXPECT_EQ(error_of(base, {{"no.such", 1.0}}), "no.such: no such parameter");
  EXPECT_EQ(error_of(base, {{"reprojection.mode", std::string("cubic")}}),
            "reprojection.mode: 'cubic' is not one of: paper, plane");
  EXPECT_EQ(error_of(base, {{"speckle.score_min", 0.95}}), "speckle.score_min: 0.95 must be < speckle.score_max (0.9)");
}

TEST(Parameters, IntegersAreAcceptedForDoubles) {
  const auto p = apply_parameters(PipelineParameters{}, {{"sonar.margin_m", int64_t{1}}});
  EXPECT_DOUBLE_EQ(p.sonar.margin_m, 1.0);
}

TEST(Parameters, PresetInABatchAppliesFirstThenTheRest) {
  const auto p = apply_parameters(PipelineParameters{}, {{"empty_space.threshold", 0.2}, {"preset", std::string("preset2")}});
  EXPECT_EQ(p.preset, "preset2");
  EXPECT_DOUBLE_EQ(p.circularity.threshold, 0.56);
  EXPECT_DOUBLE_EQ(p.empty_space.threshold, 0.2);
}

TEST(Parameters, PipelineKeepsItsOldSetWhenANewOneIsInvalid) {
  Pipeline pipeline;
  PipelineParameters bad;
  bad.speckle.r_in = 25;
  EXPECT_THROW(pipeline.set_parameters(bad), ParameterError);
  EXPECT_EQ(pipeline.parameters().speckle.r_in, 11);
}

}  // namespace
}  // namespace glassfuse::test
