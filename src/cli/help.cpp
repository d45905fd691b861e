#include "help.hpp"

#include <cstdio>

#include "names.hpp"
#include "util.hpp"

namespace mvcli {

std::string HelpFormatter::make_option_name(const CLI::Option* opt, bool positional) const {
  if (positional) return opt->get_name(true, false);
  std::string s;
  for (const auto& n : opt->get_snames()) s += (s.empty() ? "-" : ", -") + n;
  for (const auto& n : opt->get_lnames()) s += (s.empty() ? "--" : ", --") + n;
  return s;
}

namespace {
std::string command_path(const CLI::App* app);
bool is_flag(const CLI::Option* opt) { return opt->get_items_expected_max() == 0; }
}  // namespace

std::string HelpFormatter::make_usage(const CLI::App* app, std::string) const {
  std::string s = "Usage: " + command_path(app);
  if (!app->get_options([](const CLI::Option* o) { return o->nonpositional(); }).empty()) s += " [OPTIONS]";
  for (const CLI::Option* o : app->get_options([](const CLI::Option* o) { return o->get_positional(); }))
    if (!o->get_group().empty()) s += " " + o->get_name(true, false);
  if (!app->get_subcommands([](const CLI::App*) { return true; }).empty()) s += " COMMAND";
  return s + "\n";
}

std::string HelpFormatter::make_option_opts(const CLI::Option* opt) const {
  if (is_flag(opt)) return "";
  std::string s = " " + (opt->get_option_text().empty() ? std::string("VALUE") : opt->get_option_text());
  if (opt->get_items_expected_max() > 1) s += " ...";
  if (opt->get_required()) s += " (required)";
  return s;
}

std::string HelpFormatter::make_option_desc(const CLI::Option* opt) const {
  std::string d = opt->get_description();
  if (!opt->get_default_str().empty() && !is_flag(opt)) d += " [default: " + opt->get_default_str() + "]";
  return d;
}

namespace {

std::vector<std::string> subcommand_names(const CLI::App* app) {
  std::vector<std::string> names;
  for (const CLI::App* s : app->get_subcommands([](const CLI::App*) { return true; })) names.push_back(s->get_name());
  return names;
}

bool is_option(const std::string& a) { return !a.empty() && a[0] == '-'; }

// The subcommand chain named by the leading non-option words of args.
CLI::App* active_command(CLI::App& app, const std::vector<std::string>& args) {
  CLI::App* cur = &app;
  for (const auto& a : args) {
    if (is_option(a)) break;
    CLI::App* next = nullptr;
    for (CLI::App* s : cur->get_subcommands([](const CLI::App*) { return true; }))
      if (s->get_name() == a) next = s;
    if (!next) break;
    cur = next;
  }
  return cur;
}

}  // namespace

namespace {

std::string command_path(const CLI::App* app) {
  std::string p;
  for (const CLI::App* a = app; a; a = a->get_parent()) p = a->get_name() + (p.empty() ? "" : " " + p);
  return p;
}

int unknown_command(const CLI::App* parent, const std::string& word) {
  const std::vector<std::string> names = subcommand_names(parent);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  std::fprintf(stderr, "mvfit: error: '%s' is not a%s command%s; the commands are %s\nRun '%s --help' for more.\n",
               word.c_str(), parent->get_parent() ? (" " + parent->get_name()).c_str() : "n mvfit",
               did_you_mean(word, names).c_str(), list.c_str(), command_path(parent).c_str());
  return kUsage;
}

}  // namespace

std::optional<int> preparse(CLI::App& app, const std::vector<std::string>& args) {
  if (args.empty()) {  // bare `mvfit`: what can it do?
    std::printf("%s", app.help().c_str());
    return kOk;
  }
  std::vector<std::string> words = args;
  const bool help = words[0] == "help";  // `mvfit help [command ...]`
  if (help) words.erase(words.begin());
  CLI::App* cur = &app;
  for (size_t i = 0; i < words.size() && !is_option(words[i]); ++i) {
    const std::vector<std::string> subs = subcommand_names(cur);
    if (subs.empty()) break;  // a command's own positional arguments follow
    CLI::App* next = nullptr;
    for (CLI::App* s : cur->get_subcommands([](const CLI::App*) { return true; }))
      if (s->get_name() == words[i]) next = s;
    if (!next) {
      if (words[i] == "help") {  // `mvfit model help`
        std::printf("%s", cur->help().c_str());
        return kOk;
      }
      return unknown_command(cur, words[i]);
    }
    cur = next;
  }
  // An unknown long option, before CLI11 reports whatever it checks first.
  if (!help)
    for (const auto& a : args) {
      if (a == "--") break;
      if (a.rfind("--", 0) != 0) continue;
      const std::string name = a.substr(0, a.find('='));
      std::vector<std::string> known;
      bool found = false;
      for (const CLI::App* p = cur; p; p = p->get_parent())
        for (const CLI::Option* o : p->get_options()) {
          found = found || o->check_name(name);
          for (const auto& n : o->get_lnames()) known.push_back("--" + n);
        }
      if (found) continue;
      std::fprintf(stderr, "mvfit: error: unknown option %s%s\nRun '%s --help' for the options.\n", name.c_str(),
                   did_you_mean(name, known).c_str(), command_path(cur).c_str());
      return kUsage;
    }
  // `mvfit help ...`, or a command group without its subcommand (`mvfit model`).
  const bool group = !subcommand_names(cur).empty();
  const size_t depth = [&] {
    size_t d = 0;
    for (const CLI::App* a = cur; a->get_parent(); a = a->get_parent()) ++d;
    return d;
  }();
  const bool only_words = words.size() == depth;
  if (help || (group && only_words)) {
    std::printf("%s", cur->help().c_str());
    return kOk;
  }
  return std::nullopt;
}

int report_parse_error(CLI::App& app, const CLI::ParseError& e, const std::vector<std::string>& args) {
  if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kOk : kUsage;  // --help, --version
  CLI::App* cmd = active_command(app, args);
  std::string msg = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    // Name each argument nobody expected, with the closest option for a typo.
    std::vector<std::string> options;
    for (const CLI::Option* o : cmd->get_options())
      for (const auto& n : o->get_lnames()) options.push_back("--" + n);
    msg.clear();
    for (const auto& a : args) {
      bool known = false;
      for (const CLI::Option* o : cmd->get_options())
        if (is_option(a) && o->check_name(a.substr(0, a.find('=')))) known = true;
      if (!is_option(a) || known || a == "--") continue;
      const std::string name = a.substr(0, a.find('='));
      msg += std::string(msg.empty() ? "" : "; ") + "unknown option " + name + did_you_mean(name, options);
    }
    if (msg.empty()) msg = e.what();
  }
  std::fprintf(stderr, "mvfit: error: %s\nRun '%s --help' for the options.\n", msg.c_str(), command_path(cmd).c_str());
  return kUsage;
}

}  // namespace mvcli
