// ui: what a VPL program shows or says to a person (MRDS Simple Dialog and Text To Speech),
// through the host's DialogService (blocks/services.h). A scenario writes it to
// events.jsonl; `formica run DIAGRAM` prints it. Without the service the blocks fault, as the
// sensors do.
#include <algorithm>
#include <vector>

#include "blocks/library.h"
#include "blocks/services.h"
#include "engine/block/block.h"

namespace formica {

namespace {

DialogService* dialog(FireContext& c) {
  auto* robot = dynamic_cast<RobotServices*>(c.services());
  DialogService* d = robot ? robot->dialog : nullptr;
  if (!d) c.fault("service.missing", "this robot has no dialog service");
  return d;
}

// The text a dialog shows for a value: a string as it is, anything else as its text.
std::string text_of(const Value& v) {
  return v.is_string() ? v.as_string() : v.str();
}

// Alert and SayText: shown or said now; the answer (OK pressed, speech done) in the next
// microstep.
struct Message {
  static constexpr In<Value> in{0};
  static constexpr Out<std::string> out{0};

  static BlockInfo info(std::string type, std::string doc, DialogKind kind, std::string out_name,
                        std::string out_doc) {
    BlockInfo b(std::move(type), std::move(doc));
    b.input(in, "in", Type::any(), "the text: a string as it is, any other value as its text")
        .output(out, std::move(out_name), Type::string(), std::move(out_doc))
        .on_event([](FireContext& c, const Value& payload, uint64_t) {
          c.emit(out, payload.as_string());
        });
    b.on_fire(kind == DialogKind::Alert ? fire<DialogKind::Alert> : fire<DialogKind::Speech>);
    return b;
  }

  template <DialogKind kind>
  static void fire(FireContext& c) {
    DialogService* d = dialog(c);
    if (!d) return;
    std::string text = text_of(c[in]);
    d->message(kind, text);
    c.schedule(0, Value(std::move(text)));
  }
};

struct PromptState {
  std::vector<int64_t> pending;  // tickets of prompts asked and not answered yet
};

struct Prompt {
  static constexpr In<Value> in{0};
  static constexpr Out<std::string> answer{0};
  static constexpr Param<std::string> default_answer{0};

  static void ask(FireContext& c) {
    DialogService* d = dialog(c);
    if (!d) return;
    c.state<PromptState>().pending.push_back(d->prompt(text_of(c[in])));
  }

  static void answered(FireContext& c, const Value& payload, uint64_t) {
    auto a = PromptAnswer::from(payload);
    if (!a) return;
    auto& pending = c.state<PromptState>().pending;
    auto it = std::find(pending.begin(), pending.end(), a->ticket);
    if (it == pending.end()) return;  // another prompt's answer
    pending.erase(it);
    std::string text = a->text.empty() ? c[default_answer] : a->text;
    if (DialogService* d = dialog(c)) d->message(DialogKind::Answer, text);
    c.emit(answer, text);
  }

  static BlockInfo info() {
    return BlockInfo("ui.prompt",
                     "PromptDialog: shows a prompt and, when the person answers, sends the answer "
                     "in a new wave (no answer ever: it waits)")
        .input(in, "in", Type::any(), "the prompt: a string as it is, any other value as its text")
        .output(answer, "answer", Type::string(), "the person's answer")
        .param(default_answer, "default", Type::string(), Value(""), "",
               "the text the answer box starts with: an empty answer gives it")
        .state<PromptState>()
        .on_start([](FireContext& c) { c.subscribe(kChannelPromptAnswer); })
        .on_event(answered)
        .on_fire(ask);
  }
};

}  // namespace

void register_ui_blocks(BlockRegistry& r) {
  r.add(Message::info("ui.alert",
                      "AlertDialog: shows the text to the person, who presses OK at once; `out` "
                      "sends it on in the next microstep",
                      DialogKind::Alert, "out", "the text shown, once OK is pressed"));
  r.add(Message::info("ui.say",
                      "SayText: speaks the text; `done` sends it on in the next microstep",
                      DialogKind::Speech, "done", "the text spoken"));
  r.add(Prompt::info());
}

}  // namespace formica
