// Fuzzes the prompt template loader and renderer (planner_gateway/src/prompts.cpp). The first byte
// picks the prompt (system, multi_agent, advance, emit, summarizer) the rest of the input is the
// file of; the other four are empty files. It loads, or gets an i2a::Error naming the file, line
// and key; what loads renders with every placeholder that prompt may use.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "fuzz_input.hpp"
#include "i2a/planner_gateway/prompts.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    static const i2a::fuzz::InputFile file("prompt.md");
    static const i2a::fuzz::InputFile empty("empty.md");
    static const std::string& empty_path = empty.write(nullptr, 0);
    const char* names[] = {"system", "multi_agent", "advance", "emit", "summarizer"};
    const std::size_t which = data[0] % 5;
    const std::string& path = file.write(data + 1, size - 1);
    i2a::planner::PromptPaths paths{empty_path, empty_path, empty_path, empty_path, empty_path};
    std::string* const slots[] = {&paths.system, &paths.multi_agent, &paths.advance, &paths.emit, &paths.summarizer};
    *slots[which] = path;
    std::optional<i2a::planner::PromptSet> set;
    i2a::fuzz::expect_error_or_value([&] { set = i2a::planner::load_prompts(paths, "planner.prompts"); });
    if (!set) return 0;
    const std::string* const texts[] = {&set->system, &set->multi_agent, &set->advance, &set->emit, &set->summarizer};
    std::map<std::string, std::string> values;
    for (const std::string& p : i2a::planner::prompt_placeholders(names[which])) values[p] = "{{" + p + "}}";
    (void)i2a::planner::render_prompt(*texts[which], values);
    return 0;
}
