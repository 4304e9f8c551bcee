#include "rank_identity.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "optimizer/population_evaluator.hpp"

namespace deburr {

namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

std::uint64_t fnv1a(std::uint64_t hash, const char* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    hash = (hash ^ static_cast<unsigned char>(data[i])) * kFnvPrime;
  }
  return hash;
}

// The hash of a file's bytes; 0 if it cannot be read.
std::uint64_t file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  std::uint64_t hash = kFnvOffset;
  std::vector<char> block(1 << 20);
  while (in.read(block.data(), static_cast<std::streamsize>(block.size())) || in.gcount() > 0) {
    hash = fnv1a(hash, block.data(), static_cast<std::size_t>(in.gcount()));
  }
  return hash;
}

// The file of the libm this process calls for exp(), which the model uses.
std::string libm_path() {
  void* exp_function = dlsym(RTLD_DEFAULT, "exp");
  Dl_info info{};
  if (exp_function == nullptr || dladdr(exp_function, &info) == 0 || info.dli_fname == nullptr) {
    return "";
  }
  return info.dli_fname;
}

template <std::size_t N>
void copy_text(char (&to)[N], const std::string& from) {
  std::strncpy(to, from.c_str(), N - 1);
}

std::string text_of(const char* field, std::size_t size) {
  return std::string(field, strnlen(field, size));
}

// glibc's libm chooses among variants of exp, log, pow, sin, ... by the
// processor (its FMA and AVX2 versions among them), and they may differ in
// the last bit: the same libm file computes the same only on processors
// that lead it down the same path.
std::uint32_t libm_code_path() {
  __builtin_cpu_init();
  return (__builtin_cpu_supports("fma") ? 1u : 0u) | (__builtin_cpu_supports("avx2") ? 2u : 0u) |
         (__builtin_cpu_supports("avx") ? 4u : 0u) | (__builtin_cpu_supports("fma4") ? 8u : 0u);
}

std::string feature_text(std::uint32_t path) {
  std::string text;
  for (auto [bit, name] : {std::pair{1u, "FMA"}, {2u, "AVX2"}, {4u, "AVX"}, {8u, "FMA4"}}) {
    text += std::string(text.empty() ? "" : ", ") + ((path & bit) ? "" : "no ") + name;
  }
  return text;
}

}  // namespace

RankIdentity this_rank(int argc, char** argv) {
  RankIdentity identity;
  copy_text(identity.version, DEBURR_VERSION);
  identity.binary = file_hash("/proc/self/exe");
  identity.libm = file_hash(libm_path());
  identity.libm_path = libm_code_path();
  identity.command = kFnvOffset;
  for (int i = 1; i < argc; ++i) {
    identity.command = fnv1a(identity.command, argv[i], std::strlen(argv[i]) + 1);
  }
  const ProcessIdentity self = this_process();
  copy_text(identity.host, self.host);
  copy_text(identity.boot, self.boot);
  identity.pid = self.pid;
  identity.start = self.start;
  // OMP_NUM_THREADS if set, else the processors this process may run on
  // (its affinity: mpirun binds ranks to cores).
  identity.cores = resolved_threads(0);
  return identity;
}

ProcessIdentity rank_owner(const RankIdentity& identity) {
  return {text_of(identity.host, sizeof identity.host),
          text_of(identity.boot, sizeof identity.boot), identity.pid, identity.start};
}

std::optional<std::string> rank_mismatch(const RankIdentity& root, const RankIdentity& other,
                                         int rank) {
  const std::string where =
      fmt::format("rank {} (on {})", rank, text_of(other.host, sizeof other.host));
  const std::string root_version = text_of(root.version, sizeof root.version);
  const std::string other_version = text_of(other.version, sizeof other.version);
  if (root_version != other_version || root.binary != other.binary) {
    return fmt::format(
        "{} runs another deburr binary than rank 0 (deburr {}, {:016x} against deburr {}, "
        "{:016x}): results are bit-identical only with the same binary on every node",
        where, other_version, other.binary, root_version, root.binary);
  }
  if (root.libm != other.libm) {
    return fmt::format(
        "{} loads another libm than rank 0 ({:016x} against {:016x}): results are bit-identical "
        "only with the same libm on every node",
        where, other.libm, root.libm);
  }
  if (root.libm_path != other.libm_path) {
    return fmt::format(
        "{} runs on a processor that leads libm down other code paths than rank 0's ({} against "
        "{}): results are bit-identical only on nodes of the same kind",
        where, feature_text(other.libm_path), feature_text(root.libm_path));
  }
  if (root.command != other.command) {
    return fmt::format(
        "{} was started with other arguments than rank 0: every rank must run the same command "
        "(the same job)",
        where);
  }
  return std::nullopt;
}

}  // namespace deburr
