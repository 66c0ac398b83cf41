// The hashing encoder and the once-per-instruction setpoint cache.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "i2a/controller/language_encoder.hpp"
#include "i2a/core/error.hpp"

namespace i2a::controller {
namespace {

std::vector<float> embed(HashingEncoder& e, const std::string& text) {
    std::vector<float> v(e.dim());
    const EncodeResult r = e.encode(text, v.data());
    EXPECT_TRUE(r.ok()) << r.error;
    return v;
}

double cosine(const std::vector<float>& a, const std::vector<float>& b) {
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d += a[i] * b[i];
    return d;  // both unit norm
}

TEST(HashingEncoder, DeterministicUnitNorm384) {
    HashingEncoder e;
    EXPECT_EQ(e.dim(), 384u);
    EXPECT_EQ(e.name(), "hashing-384");
    const auto a = embed(e, "Pick up the red key, then open the door.");
    const auto b = embed(e, "pick up the RED key then open the door");
    EXPECT_EQ(a, b) << "case and punctuation do not matter";
    double n = 0;
    for (float v : a) n += v * v;
    EXPECT_NEAR(n, 1.0, 1e-5);
    HashingEncoder other;
    EXPECT_EQ(embed(other, "go left"), embed(e, "go left")) << "no hidden state";
}

TEST(HashingEncoder, SimilarTextIsCloser) {
    HashingEncoder e;
    const auto base = embed(e, "chop the onion on the cutting board");
    const auto near = embed(e, "chop the onions on the board");
    const auto far = embed(e, "jump over the lava pit");
    EXPECT_GT(cosine(base, near), 0.5);
    EXPECT_LT(std::fabs(cosine(base, far)), 0.3);
    EXPECT_NE(embed(e, "go left then right"), embed(e, "go right then left")) << "word order counts (bigrams)";
}

TEST(HashingEncoder, Errors) {
    HashingEncoder e;
    std::vector<float> v(e.dim());
    EXPECT_FALSE(e.encode("  ,;!  ", v.data()).ok());
    EXPECT_FALSE(e.encode("", v.data()).ok());
    EXPECT_FALSE(e.encode("go", nullptr).ok());
    EXPECT_THROW(HashingEncoder(0), ConfigError);
    EXPECT_THROW(HashingEncoder(Setpoint::kCapacity + 1), ConfigError);
    EXPECT_EQ(HashingEncoder(16).dim(), 16u);
}

// A stand-in for a remote embeddings client: counts calls and can fail.
class FakeEncoder final : public LanguageEncoder {
  public:
    std::size_t dim() const noexcept override { return 8; }
    std::string name() const override { return "fake"; }
    EncodeResult encode(std::string_view text, float* out) noexcept override {
        ++calls;
        if (fail) return {"HTTP 503 from the embeddings endpoint"};
        for (std::size_t i = 0; i < 8; ++i) out[i] = static_cast<float>(text.size() + i);
        return {};
    }
    int calls = 0;
    bool fail = false;
};

TEST(InstructionEncoder, EncodesOncePerInstructionId) {
    FakeEncoder fake;
    InstructionEncoder ie(fake);
    EXPECT_FALSE(ie.setpoint().active);
    ASSERT_TRUE(ie.update(1, "go").ok());
    for (int i = 0; i < 100; ++i) ASSERT_TRUE(ie.update(1, "go").ok());  // every control step
    EXPECT_EQ(fake.calls, 1);
    EXPECT_TRUE(ie.setpoint().active);
    EXPECT_EQ(ie.setpoint().instruction_id, 1u);
    EXPECT_EQ(ie.setpoint().dim, 8u);
    EXPECT_EQ(ie.setpoint().embedding[0], 2.0f);
    ie.clear();
    EXPECT_FALSE(ie.setpoint().active);
    ASSERT_TRUE(ie.update(1, "go").ok());
    EXPECT_EQ(fake.calls, 1);
    ASSERT_TRUE(ie.update(2, "stop now").ok());
    EXPECT_EQ(fake.calls, 2);
    EXPECT_EQ(ie.setpoint().embedding[0], 8.0f);
}

TEST(InstructionEncoder, FailureKeepsThePreviousSetpoint) {
    FakeEncoder fake;
    InstructionEncoder ie(fake);
    ASSERT_TRUE(ie.update(1, "go").ok());
    fake.fail = true;
    const EncodeResult r = ie.update(2, "stop");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error.find("fake: HTTP 503"), std::string::npos);
    EXPECT_EQ(ie.setpoint().instruction_id, 1u);
    fake.fail = false;
    EXPECT_TRUE(ie.update(2, "stop").ok()) << "a failed id is retried";
    EXPECT_EQ(ie.setpoint().instruction_id, 2u);
}

TEST(Setpoint, MakeSetpointChecks) {
    Setpoint sp;
    std::vector<float> v(Setpoint::kCapacity + 1, 0.5f);
    EXPECT_FALSE(make_setpoint(1, v.data(), v.size(), sp).ok());
    v[2] = NAN;
    EXPECT_FALSE(make_setpoint(1, v.data(), 10, sp).ok());
    EXPECT_TRUE(make_setpoint(3, v.data(), 2, sp).ok());
    EXPECT_EQ(sp.dim, 2u);
    EXPECT_TRUE(sp.active);
    EXPECT_EQ(sp.embedding[2], 0.0f);
}

}  // namespace
}  // namespace i2a::controller
