#include "tools/subprocess.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include <glog/logging.h>

extern char** environ;

namespace ssli::tools {
namespace {

// argv[0] as execvp would find it: itself when it holds a '/', else the first
// executable file of that name on PATH. False with errno's reason otherwise.
bool FindProgram(const std::string& name, std::string* path, std::string* reason) {
  if (name.find('/') != std::string::npos) {
    *path = name;
    if (::access(name.c_str(), X_OK) == 0) return true;
    *reason = std::strerror(errno);
    return false;
  }
  const char* env_path = std::getenv("PATH");
  const std::string dirs = env_path != nullptr ? env_path : "/usr/local/bin:/usr/bin:/bin";
  for (size_t begin = 0; begin <= dirs.size();) {
    size_t end = dirs.find(':', begin);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = end > begin ? dirs.substr(begin, end - begin) : ".";
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) {
      *path = candidate;
      return true;
    }
    begin = end + 1;
  }
  *reason = std::strerror(ENOENT);
  return false;
}

}  // namespace

std::string ShellQuoteCommand(const std::vector<std::string>& argv) {
  std::string out;
  for (const std::string& arg : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789_-+=.,/:@%") == std::string::npos;
    if (plain) {
      out += arg;
      continue;
    }
    out += '\'';
    for (char c : arg) {
      if (c == '\'')
        out += "'\\''";
      else
        out += c;
    }
    out += '\'';
  }
  return out;
}

bool RunSubprocess(const std::vector<std::string>& argv, const SubprocessOptions& options,
                   std::string* error) {
  CHECK(!argv.empty());
  const std::string log_note =
      options.log_path.empty() ? std::string() : " (log: " + options.log_path + ")";
  if (!options.log_path.empty()) {
    std::ofstream log(options.log_path, std::ios::app);
    if (!log) {
      *error = options.log_path + ": cannot open log file";
      return false;
    }
    log << "$ ";
    if (!options.working_dir.empty()) log << "(cd " << options.working_dir << ") ";
    log << ShellQuoteCommand(argv) << "\n";
  }

  // Environment: the parent's, with the overrides replacing same-named
  // variables.
  std::map<std::string, std::string> overrides(options.environment.begin(),
                                               options.environment.end());
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    if (overrides.count(name) == 0) env_strings.push_back(std::move(entry));
  }
  for (const auto& [name, value] : overrides) env_strings.push_back(name + "=" + value);
  std::vector<char*> envp;
  for (std::string& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);

  // The program is found here so that a missing one is reported as such, not
  // as setpriv's exit status.
  std::string program, reason;
  if (!FindProgram(argv[0], &program, &reason)) {
    *error = argv[0] + ": cannot start: " + reason + log_note;
    return false;
  }
  std::vector<std::string> args = {"setpriv", "--pdeathsig", "KILL", "--", program};
  args.insert(args.end(), argv.begin() + 1, argv.end());
  std::vector<char*> c_argv;
  for (std::string& a : args) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string out_path = options.log_path.empty() ? "/dev/null" : options.log_path;
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  if (!options.working_dir.empty()) {
    posix_spawn_file_actions_addchdir_np(&actions, options.working_dir.c_str());
  }
  pid_t pid = 0;
  const int spawn_status =
      posix_spawnp(&pid, c_argv[0], &actions, nullptr, c_argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_status != 0) {
    *error = argv[0] + ": cannot start setpriv: " + std::strerror(spawn_status) + log_note;
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      *error = argv[0] + ": waitpid failed: " + std::strerror(errno) + log_note;
      return false;
    }
  }
  if (WIFSIGNALED(status)) {
    *error = argv[0] + ": killed by signal " + std::to_string(WTERMSIG(status)) + log_note;
    return false;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    *error = argv[0] + ": exited with status " + std::to_string(WEXITSTATUS(status)) + log_note;
    return false;
  }
  return true;
}

}  // namespace ssli::tools
