// Safetensors round trips and the one clear error of each malformed file.
#include "i2a/controller/weights.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "i2a/controller/controller.hpp"
#include "i2a/core/error.hpp"
#include "test_support.hpp"

namespace i2a::controller::test {
namespace {

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_all(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Splits a file into its JSON header and data, and puts them back together.
struct Parts {
    nlohmann::json header;
    std::string data;

    static Parts of(const std::string& bytes) {
        std::uint64_t n = 0;
        std::memcpy(&n, bytes.data(), 8);
        return {nlohmann::json::parse(bytes.substr(8, n)), bytes.substr(8 + n)};
    }
    std::string bytes() const {
        const std::string h = header.dump();
        std::uint64_t n = h.size();
        std::string out(8, '\0');
        std::memcpy(out.data(), &n, 8);
        return out + h + data;
    }
};

::testing::AssertionResult fails_with(const std::string& path, const HyperParams& hp, const std::string& needle) {
    try {
        (void)Weights::load(path, hp);
    } catch (const Error& e) {
        if (std::string(e.what()).find(needle) != std::string::npos) return ::testing::AssertionSuccess();
        return ::testing::AssertionFailure() << "error '" << e.what() << "' does not mention '" << needle << "'";
    }
    return ::testing::AssertionFailure() << "loaded without error";
}

class WeightsFile : public ::testing::Test {
  protected:
    HyperParams hp = sizes("tiny");
    TempDir dir{"weights"};
    std::string good = dir.file("good.safetensors");
    std::string bad = dir.file("bad.safetensors");

    void SetUp() override { perturbed_weights(hp, 3).save(good); }
};

TEST_F(WeightsFile, RoundTripIsBitIdentical) {
    const Weights w = perturbed_weights(hp, 3);
    const Weights back = Weights::load(good, hp);
    ASSERT_EQ(back.tensors().size(), w.tensors().size());
    for (const auto& [name, t] : w.tensors()) {
        const Tensor& u = back.at(name);
        EXPECT_EQ(u.shape, t.shape) << name;
        ASSERT_EQ(u.data.size(), t.data.size()) << name;
        EXPECT_EQ(std::memcmp(u.data.data(), t.data.data(), t.data.size() * 4), 0) << name;
    }
    // Saving what was loaded gives the same bytes.
    const std::string again = dir.file("again.safetensors");
    back.save(again);
    EXPECT_EQ(read_all(again), read_all(good));
    EXPECT_EQ(back.metadata().at("i2a.deter"), std::to_string(hp.deter));
}

// Weights of another preset run without naming it: the model's sizes come from the file, the environment's
// (observation, actions) stay the caller's and are checked on load as before.
TEST_F(WeightsFile, ModelSizesComeFromTheFileAndTheEnvironmentsFromTheCaller) {
    const HyperParams big = sizes("size1m");
    const std::string path = dir.file("size1m.safetensors");
    perturbed_weights(big, 3).save(path);
    EXPECT_TRUE(fails_with(path, hp, "__metadata__ 'i2a.")) << "a tiny configuration does not load size1m weights";
    const HyperParams got = model_sizes_in(path, hp);
    EXPECT_EQ(got.deter, big.deter);
    EXPECT_EQ(got.hidden, big.hidden);
    EXPECT_EQ(got.units, big.units);
    EXPECT_EQ(got.stoch, big.stoch);
    EXPECT_EQ(got.classes, big.classes);
    EXPECT_EQ(got.blocks, big.blocks);
    EXPECT_EQ(got.enc_layers, big.enc_layers);
    EXPECT_EQ(got.value_bins, big.value_bins);
    EXPECT_NO_THROW((void)Weights::load(path, got));
    HyperParams other_env = hp;
    other_env.obs_dim = hp.obs_dim + 1;
    const HyperParams mismatched = model_sizes_in(path, other_env);
    EXPECT_EQ(mismatched.obs_dim, other_env.obs_dim) << "the environment's size is not taken from the file";
    EXPECT_TRUE(fails_with(path, mismatched, "'i2a.obs_dim'"));
    // A malformed size names the file and the key.
    std::string bytes = read_all(path);
    const std::string key = "\"i2a.deter\":\"" + std::to_string(big.deter) + "\"";
    const auto at = bytes.find(key);
    ASSERT_NE(at, std::string::npos);
    bytes.replace(at + key.size() - 2, 1, "x");
    write_all(bad, bytes);
    try {
        (void)model_sizes_in(bad, hp);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(bad + ": __metadata__ 'i2a.deter' is '"), std::string::npos) << e.what();
    }
}

TEST_F(WeightsFile, Bf16FileLoadsRounded) {
    const std::string path = dir.file("bf16.safetensors");
    const Weights w = perturbed_weights(hp, 3);
    w.save(path, FileDtype::bf16);
    const Weights back = Weights::load(path, hp);
    const auto& a = w.at("rssm.dynin0.weight").data;
    const auto& b = back.at("rssm.dynin0.weight").data;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(b[i], a[i], std::fabs(a[i]) * 0.004f + 1e-30f);
    EXPECT_LT(read_all(path).size(), read_all(good).size());
}

TEST_F(WeightsFile, MissingTensor) {
    Parts p = Parts::of(read_all(good));
    p.header.erase("stop.out.weight");
    write_all(bad, p.bytes());
    EXPECT_TRUE(fails_with(bad, hp, "tensor 'stop.out.weight': missing"));
}

TEST_F(WeightsFile, WrongShape) {
    Parts p = Parts::of(read_all(good));
    auto& t = p.header["rssm.post.out.weight"];
    t["shape"] = {t["shape"][1], t["shape"][0]};  // transposed: same byte count, wrong shape
    write_all(bad, p.bytes());
    EXPECT_TRUE(fails_with(bad, hp, "tensor 'rssm.post.out.weight': has shape [32, 128], expected [128, 32]"));
}

TEST_F(WeightsFile, TruncatedData) {
    const std::string bytes = read_all(good);
    write_all(bad, bytes.substr(0, bytes.size() - 10));
    // The last tensor in the file (name order) runs past the end.
    EXPECT_TRUE(fails_with(bad, hp, "truncated file"));
    EXPECT_TRUE(fails_with(bad, hp, "tensor 'value.out.weight'"));
}

TEST_F(WeightsFile, TruncatedHeader) {
    write_all(bad, read_all(good).substr(0, 100));
    EXPECT_TRUE(fails_with(bad, hp, "truncated file: the header needs"));
    write_all(bad, "abc");
    EXPECT_TRUE(fails_with(bad, hp, "no header length"));
}

TEST_F(WeightsFile, NaNValue) {
    Weights w = perturbed_weights(hp, 3);
    w.at("actor.1.bias").data[5] = std::numeric_limits<float>::quiet_NaN();
    w.save(bad);
    EXPECT_TRUE(fails_with(bad, hp, "tensor 'actor.1.bias': holds a non-finite value (nan) at flat index 5"));
    w.at("actor.1.bias").data[5] = std::numeric_limits<float>::infinity();
    EXPECT_THROW(Model::create(hp, w), Error);
}

TEST_F(WeightsFile, WrongDtype) {
    Parts p = Parts::of(read_all(good));
    auto& t = p.header["lang.null"];
    t["dtype"] = "I32";  // same width, unsupported
    write_all(bad, p.bytes());
    EXPECT_TRUE(fails_with(bad, hp, "tensor 'lang.null': dtype I32 is not supported"));
    t["dtype"] = "Q4";
    write_all(bad, p.bytes());
    EXPECT_TRUE(fails_with(bad, hp, "tensor 'lang.null': unknown dtype 'Q4'"));
}

TEST_F(WeightsFile, SizeMismatchBetweenShapeAndOffsets) {
    Parts p = Parts::of(read_all(good));
    auto& off = p.header["lang.proj.bias"]["data_offsets"];
    off[1] = off[1].get<std::uint64_t>() - 4;
    write_all(bad, p.bytes());
    EXPECT_TRUE(
        fails_with(bad, hp, "tensor 'lang.proj.bias': shape [32] of F32 needs 128 bytes but data_offsets give 124"));
}

TEST_F(WeightsFile, OverlappingTensors) {
    Parts p = Parts::of(read_all(good));
    p.header["lang.proj.bias"]["data_offsets"] = p.header["lang.null"]["data_offsets"];
    p.header["lang.proj.bias"]["shape"] = p.header["lang.null"]["shape"];
    write_all(bad, p.bytes());
    EXPECT_TRUE(fails_with(bad, hp, "data overlaps tensor"));
}

TEST_F(WeightsFile, UnknownAndIgnoredTensors) {
    Parts p = Parts::of(read_all(good));
    const std::uint64_t end = p.data.size();
    p.data += std::string(8, '\0');
    p.header["rssm.prior.0.weight"] = {{"dtype", "F32"}, {"shape", {2}}, {"data_offsets", {end, end + 8}}};
    write_all(bad, p.bytes());
    EXPECT_NO_THROW((void)Weights::load(bad, hp)) << "trainer-only tensors are ignored";
    p.header["actor.7.weight"] = p.header["rssm.prior.0.weight"];
    p.header.erase("rssm.prior.0.weight");
    write_all(bad, p.bytes());
    EXPECT_TRUE(fails_with(bad, hp, "tensor 'actor.7.weight': unknown to this model"));
}

TEST_F(WeightsFile, HeaderNotJson) {
    std::string bytes = read_all(good);
    bytes[8] = '#';  // the opening brace
    write_all(bad, bytes);
    EXPECT_TRUE(fails_with(bad, hp, "header is not valid JSON"));
}

TEST_F(WeightsFile, SizesMetadataMustMatch) {
    HyperParams other = hp;
    other.classes = 8;  // different sizes: first reported through the metadata, naming the key
    EXPECT_TRUE(fails_with(good, other, "__metadata__ 'i2a.classes' is 4 but the configuration has 8"));
}

TEST_F(WeightsFile, MissingFile) { EXPECT_TRUE(fails_with(dir.file("nope.safetensors"), hp, "cannot open the file")); }

TEST_F(WeightsFile, FailedSaveKeepsTheOldFile) {
    const std::string before = read_all(good);
    Weights w = perturbed_weights(hp, 4);
    EXPECT_THROW(w.save(dir.file("no-such-dir/x.safetensors")), Error);
    EXPECT_EQ(read_all(good), before);
}

TEST(WeightsInit, SeededAndDistinct) {
    const HyperParams hp = sizes("tiny");
    const Weights a = Weights::random(hp, 9), b = Weights::random(hp, 9), c = Weights::random(hp, 10);
    const auto& ta = a.at("rssm.dyngru.weight").data;
    EXPECT_EQ(ta, b.at("rssm.dyngru.weight").data);
    EXPECT_NE(ta, c.at("rssm.dyngru.weight").data);
    double sum = 0, sq = 0;
    for (float v : ta) sum += v, sq += v * v;
    // Block-diagonal weights [8, 24, 8]: fan-in 8, std 1/sqrt(8) truncated at 2 sigma (~0.88 of it).
    const double std = std::sqrt(sq / ta.size() - (sum / ta.size()) * (sum / ta.size()));
    EXPECT_NEAR(std, 0.88 / std::sqrt(8.0), 0.03);
    for (float v : a.at("actor.0.norm.scale").data) EXPECT_EQ(v, 1.0f);
    for (float v : a.at("actor.0.bias").data) EXPECT_EQ(v, 0.0f);
    EXPECT_NO_THROW(a.validate(hp));
}

}  // namespace
}  // namespace i2a::controller::test
