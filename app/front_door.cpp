#include "front_door.h"

#include <algorithm>

#include "meshemd/io/vertex_list.h"

namespace meshemd::cli {

std::string flag_of(const std::string& name) {
  std::string f = "--" + name;
  std::replace(f.begin(), f.end(), '_', '-');
  return f;
}

std::shared_ptr<ParameterFlags> add_parameters(CLI::App* cmd, const std::vector<Parameter>& parameters,
                                               const std::vector<std::string>& skip) {
  auto flags = std::make_shared<ParameterFlags>();
  flags->command = cmd;
  flags->flags.reserve(parameters.size());
  for (const Parameter& p : parameters) {
    if (std::find(skip.begin(), skip.end(), p.name) != skip.end()) continue;
    ParameterFlags::Flag f{&p, nullptr, {}, false, false};
    std::string help = p.help;
    if (!p.choices.empty()) {
      std::string list;
      for (const std::string& c : p.choices) list += (list.empty() ? "" : ", ") + c;
      help += " {" + list + (p.also_indices ? ", or a vertex-list FILE" : "") + "}";
    }
    if (p.kind == ValueKind::Indices) help += " (a vertex-list FILE)";
    const bool preset_default = p.default_text.rfind("from the preset", 0) == 0;
    flags->flags.push_back(f);
    ParameterFlags::Flag& slot = flags->flags.back();
    if (p.kind == ValueKind::Flag && !preset_default) {
      slot.negated = p.default_text == "on";
      const std::string name = slot.negated ? "--no-" + flag_of(p.name).substr(2) : flag_of(p.name);
      slot.option = cmd->add_flag(name, slot.set, help + (slot.negated ? " (on unless given)" : ""));
    } else {
      if (p.kind == ValueKind::Flag) help += " {on, off}";
      slot.option = cmd->add_option(flag_of(p.name), slot.values, help);
      const char* type = p.kind == ValueKind::Integer   ? "INT"
                         : p.kind == ValueKind::Real    ? "NUMBER"
                         : p.kind == ValueKind::Flag    ? "on|off"
                         : p.kind == ValueKind::Reals   ? "LIST"
                         : p.kind == ValueKind::Indices ? "FILE"
                         : p.also_indices               ? "NAME|FILE"
                         : p.also_real                  ? "NAME|NUMBER"
                                                        : "NAME";
      slot.option->type_name(type);
      if (!p.default_text.empty()) slot.option->default_str(p.default_text);
      if (!p.repeatable) slot.option->expected(1);
      slot.option->allow_extra_args(false);
    }
  }
  return flags;
}

Arguments arguments_of(const ParameterFlags& flags) {
  // In the order given: each flag's values are in order, and parse_order() interleaves them.
  std::vector<size_t> next(flags.flags.size(), 0);
  Arguments args;
  for (const CLI::Option* opt : flags.command->parse_order()) {
    for (size_t k = 0; k < flags.flags.size(); ++k) {
      const ParameterFlags::Flag& f = flags.flags[k];
      if (f.option != opt) continue;
      const Parameter& p = *f.parameter;
      if (p.kind == ValueKind::Flag && f.values.empty() && f.set) {
        if (next[k]++ == 0) args.push_back({p.name, !f.negated});
        continue;
      }
      if (next[k] >= f.values.size()) continue;
      const std::string& v = f.values[next[k]++];
      const bool keyword = std::find(p.choices.begin(), p.choices.end(), v) != p.choices.end();
      if ((p.also_indices && !keyword) || p.kind == ValueKind::Indices) {
        args.push_back({p.name, read_vertex_list(v)});  // a vertex-list FILE
      } else {
        args.push_back({p.name, v});
      }
    }
  }
  return args;
}

std::vector<std::string> files_of(const ParameterFlags& flags) {
  std::vector<std::string> files;
  for (const ParameterFlags::Flag& f : flags.flags) {
    const Parameter& p = *f.parameter;
    for (const std::string& v : f.values)
      if (p.kind == ValueKind::Indices ||
          (p.also_indices && std::find(p.choices.begin(), p.choices.end(), v) == p.choices.end()))
        files.push_back(v);
  }
  return files;
}

std::string cli_message(const InvalidArgument& e) { return e.spelled(flag_of(e.parameter())); }

}  // namespace meshemd::cli
