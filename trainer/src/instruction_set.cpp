// The evaluation's own instruction list (instruction_set.hpp).
#include "i2a/trainer/instruction_set.hpp"

#include "i2a/core/error.hpp"
#include "yaml_node.hpp"

namespace i2a::trainer {

std::vector<InstructionItem> load_instruction_set(const std::string& path, const std::vector<Subtask>& vocabulary) {
    const yaml::Node root = yaml::Node::load_file(path);
    if (!root.is_sequence()) {
        throw ConfigError(path, root.line(), "", "expected a list of {text, task} entries");
    }
    std::string names;
    for (const Subtask& s : vocabulary) names += (names.empty() ? "" : ", ") + s.name;
    std::vector<InstructionItem> out;
    std::size_t index = 0;
    for (const yaml::Node& e : root.elements()) {
        const std::string where = "[" + std::to_string(index++) + "]";
        if (!e.is_map()) throw ConfigError(path, e.line(), where, "expected a map {text, task}");
        e.expect_keys({"text", "task"});
        for (const char* key : {"text", "task"}) {
            if (!e[key].defined()) throw ConfigError(path, e.line(), where + "." + key, "missing");
        }
        InstructionItem item;
        item.text = e["text"].as_string();
        item.task = e["task"].as_string();
        item.line = e.line();
        if (item.text.find_first_not_of(" \t\r\n") == std::string::npos) {
            throw ConfigError(path, e["text"].line(), where + ".text", "is empty");
        }
        bool known = false;
        for (const Subtask& s : vocabulary) known = known || s.name == item.task;
        if (!known) {
            throw ConfigError(path, e["task"].line(), where + ".task",
                              "unknown task '" + item.task + "' (the vocabulary has: " + names + ")");
        }
        out.push_back(std::move(item));
    }
    if (out.empty()) throw ConfigError(path, root.line(), "", "the list has no instruction");
    return out;
}

namespace {

class ListJudge final : public SubtaskJudge {
  public:
    ListJudge(const SubtaskJudge& base, const std::vector<InstructionItem>& items) : base_(base) {
        vocab_ = base.vocabulary();
        for (Subtask& s : vocab_) {
            s.held_out.clear();
            for (const InstructionItem& i : items) {
                if (i.task == s.name) s.held_out.push_back(i.text);
            }
        }
    }
    std::vector<Subtask> vocabulary() const override { return vocab_; }
    std::int32_t completed_at_end(const Step* steps, std::size_t count) const override {
        return base_.completed_at_end(steps, count);
    }
    bool completes(const Step* steps, std::size_t count, std::int32_t subtask) const override {
        return base_.completes(steps, count, subtask);
    }

  private:
    const SubtaskJudge& base_;
    std::vector<Subtask> vocab_;
};

}  // namespace

std::unique_ptr<SubtaskJudge> judge_with_instructions(const SubtaskJudge& base,
                                                      const std::vector<InstructionItem>& items) {
    return std::make_unique<ListJudge>(base, items);
}

}  // namespace i2a::trainer
