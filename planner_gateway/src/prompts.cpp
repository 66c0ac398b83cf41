#include "i2a/planner_gateway/prompts.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "i2a/core/error.hpp"

namespace i2a::planner {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> planner_names = {"agent_id", "task",  "step",     "memory",     "plan",
                                                "draft",    "p_stop", "feedback", "instruction", "inbox",
                                                "outbox",   "peers", "text_state", "frames", "max_instruction_chars"};
const std::vector<std::string> summarizer_names = {"task", "frames", "actions", "steps"};

struct Placeholder {
    std::string name;
    int line;
};

std::vector<Placeholder> placeholders_in(const std::string& text) {
    std::vector<Placeholder> out;
    std::size_t pos = 0;
    while ((pos = text.find("{{", pos)) != std::string::npos) {
        const std::size_t end = text.find("}}", pos + 2);
        if (end == std::string::npos) break;
        const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
        out.push_back({text.substr(pos + 2, end - pos - 2), line});
        pos = end + 2;
    }
    return out;
}

std::string read_text(const std::string& path, const std::string& key) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path, 0, key, "cannot read prompt file");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string executable_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : exe.parent_path().string();
}

std::string load_one(const std::string& override_path, const std::string& shipped_dir, const std::string& name,
                     const std::string& key) {
    const std::string path = override_path.empty() ? (fs::path(shipped_dir) / (name + ".md")).string() : override_path;
    std::string text = read_text(path, key);
    const std::vector<std::string> known = prompt_placeholders(name);
    for (const Placeholder& p : placeholders_in(text)) {
        if (std::find(known.begin(), known.end(), p.name) == known.end()) {
            std::string list;
            for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
            throw ConfigError(path, p.line, key, "unknown placeholder {{" + p.name + "}} (known: " + list + ")");
        }
    }
    return text;
}

}  // namespace

std::vector<std::string> prompt_placeholders(const std::string& prompt_name) {
    return prompt_name == "summarizer" ? summarizer_names : planner_names;
}

std::string shipped_prompts_dir() {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("I2A_PROMPTS_DIR"); env != nullptr && *env != '\0') candidates.emplace_back(env);
    if (const std::string exe = executable_dir(); !exe.empty()) {
        candidates.push_back((fs::path(exe) / ".." / "share" / "i2a" / "prompts").lexically_normal().string());
    }
#ifdef I2A_PROMPTS_INSTALL_DIR
    candidates.emplace_back(I2A_PROMPTS_INSTALL_DIR);
#endif
#ifdef I2A_PROMPTS_SOURCE_DIR
    candidates.emplace_back(I2A_PROMPTS_SOURCE_DIR);
#endif
    for (const auto& dir : candidates) {
        std::error_code ec;
        if (fs::is_regular_file(fs::path(dir) / "system.md", ec)) return dir;
    }
    std::string tried;
    for (const auto& dir : candidates) tried += (tried.empty() ? "" : ", ") + dir;
    throw ConfigError("", 0, "", "cannot find the planner prompts (system.md); tried: " + tried +
                                     " (set I2A_PROMPTS_DIR or planner.prompts)");
}

PromptSet load_prompts(const PromptPaths& paths, const std::string& key_prefix) {
    const bool all_overridden = !paths.system.empty() && !paths.multi_agent.empty() && !paths.advance.empty() &&
                                !paths.emit.empty() && !paths.summarizer.empty();
    const std::string dir = all_overridden ? std::string() : shipped_prompts_dir();
    PromptSet set;
    set.system = load_one(paths.system, dir, "system", key_prefix + ".system");
    set.multi_agent = load_one(paths.multi_agent, dir, "multi_agent", key_prefix + ".multi_agent");
    set.advance = load_one(paths.advance, dir, "advance", key_prefix + ".advance");
    set.emit = load_one(paths.emit, dir, "emit", key_prefix + ".emit");
    set.summarizer = load_one(paths.summarizer, dir, "summarizer", key_prefix + ".summarizer");
    return set;
}

std::string render_prompt(const std::string& text, const std::map<std::string, std::string>& values) {
    std::string out;
    out.reserve(text.size());
    std::size_t pos = 0;
    for (;;) {
        const std::size_t open = text.find("{{", pos);
        const std::size_t close = open == std::string::npos ? open : text.find("}}", open + 2);
        if (close == std::string::npos) {
            out.append(text, pos, std::string::npos);
            return out;
        }
        out.append(text, pos, open - pos);
        const auto it = values.find(text.substr(open + 2, close - open - 2));
        if (it != values.end()) out += it->second;
        pos = close + 2;
    }
}

}  // namespace i2a::planner
