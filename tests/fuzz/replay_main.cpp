// Replay driver for the fuzz targets in the normal (g++) build, where libFuzzer is not there.
//
//     fuzz_<target> [--mutations N] [--seed S] [--max-input-seconds T] PATH...
//
// Runs LLVMFuzzerTestOneInput on every file of the PATHs (files, or directories read
// non-recursively in name order; a missing directory counts as empty), then on N
// deterministic mutations of them (bit flips, byte and integer overwrites, truncations,
// insertions, deletions, duplicated chunks, splices of two files, numbers in text replaced by
// extreme ones), drawn with a fixed seed so that every run tries the same inputs. An
// exception escaping the target, a crash (signal) or an input slower than T seconds (default
// 5) fails the run; the input is saved as fuzz-failure-<target>.bin in the working directory
// so it can be replayed (`fuzz_<target> fuzz-failure-<target>.bin`) and committed under
// tests/fuzz/regressions/<target>/ once fixed.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace
{
namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

std::string targetName;
std::string failurePath;
/// The input being run, for the signal handler (which may only use async-signal-safe calls).
const std::uint8_t* currentData = nullptr;
std::size_t currentSize = 0;

void saveCurrent()
{
  const int fd = ::open(failurePath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  std::size_t done = 0;
  while (done < currentSize)
  {
    const ssize_t n = ::write(fd, currentData + done, currentSize - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

extern "C" void onSignal(int sig)
{
  const char msg[] = "\nfuzz replay: the target crashed (signal); its input is saved as ";
  (void)!::write(2, msg, sizeof msg - 1);
  (void)!::write(2, failurePath.c_str(), failurePath.size());
  (void)!::write(2, "\n", 1);
  saveCurrent();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

Bytes readFile(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct Mutator
{
  std::mt19937_64 rng;
  const std::vector<Bytes>& corpus;

  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); }

  void mutateOnce(Bytes& b)
  {
    static const std::uint8_t interestingBytes[] = {0, 1, 0x7f, 0x80, 0xff, '0', '9', '-',
                                                    '.', 'e', '\n', ',', '"', '[', '{', ' '};
    static const std::uint64_t interestingInts[] = {0,          1,          0x7f,
                                                    0xff,       0x7fff,     0xffff,
                                                    0x7fffffff, 0xffffffff, 0x80000000,
                                                    0x04000000, UINT64_MAX, 0x7fffffffffffffff};
    static const char* const extremeNumbers[] = {"nan", "-nan", "inf", "-inf", "1e308", "-1e308",
                                                 "1e-320", "-1", "0", "-0", "999999999999",
                                                 "2147483648", "-2147483649", "0x10", "1e", "",
                                                 "18446744073709551616"};
    switch (below(10))
    {
      case 0:  // flip a bit
        if (!b.empty()) b[below(b.size())] ^= static_cast<std::uint8_t>(1u << below(8));
        break;
      case 1:  // a random byte
        if (!b.empty()) b[below(b.size())] = static_cast<std::uint8_t>(rng());
        break;
      case 2:  // an interesting byte
        if (!b.empty()) b[below(b.size())] = interestingBytes[below(sizeof interestingBytes)];
        break;
      case 3:  // an interesting 1, 2, 4 or 8-byte integer (little endian), e.g. a length field
      {
        const std::size_t width = std::size_t(1) << below(4);
        if (b.size() < width) break;
        const std::size_t at = below(b.size() - width + 1);
        const std::uint64_t v = interestingInts[below(std::size(interestingInts))];
        for (std::size_t i = 0; i < width; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
        break;
      }
      case 4:  // truncate
        b.resize(below(b.size() + 1));
        break;
      case 5:  // insert random bytes
      {
        const std::size_t at = below(b.size() + 1), n = 1 + below(8);
        Bytes insert(n);
        for (auto& x : insert) x = static_cast<std::uint8_t>(rng());
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), insert.begin(), insert.end());
        break;
      }
      case 6:  // delete a range
      {
        if (b.empty()) break;
        const std::size_t at = below(b.size()), n = 1 + below(std::min<std::size_t>(64, b.size() - at));
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(at),
                b.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
      }
      case 7:  // duplicate a chunk elsewhere
      {
        if (b.empty() || b.size() > (1u << 20)) break;
        const std::size_t from = below(b.size()), n = 1 + below(std::min<std::size_t>(256, b.size() - from));
        const Bytes chunk(b.begin() + static_cast<std::ptrdiff_t>(from),
                          b.begin() + static_cast<std::ptrdiff_t>(from + n));
        const std::size_t to = below(b.size() + 1);
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(to), chunk.begin(), chunk.end());
        break;
      }
      case 8:  // splice: a prefix of this input with a suffix of another
      {
        const Bytes& other = corpus[below(corpus.size())];
        const std::size_t cut = below(b.size() + 1), from = below(other.size() + 1);
        b.resize(cut);
        b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
      case 9:  // a number in text replaced by an extreme one
      {
        std::vector<std::size_t> starts;
        for (std::size_t i = 0; i < b.size(); ++i)
          if (b[i] >= '0' && b[i] <= '9' && (i == 0 || !(b[i - 1] >= '0' && b[i - 1] <= '9')))
            starts.push_back(i);
        if (starts.empty()) break;
        const std::size_t at = starts[below(starts.size())];
        std::size_t end = at;
        while (end < b.size() && ((b[end] >= '0' && b[end] <= '9') || b[end] == '.')) ++end;
        const std::string replacement = extremeNumbers[below(std::size(extremeNumbers))];
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(end));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), replacement.begin(), replacement.end());
        break;
      }
    }
  }

  Bytes next()
  {
    Bytes b = corpus[below(corpus.size())];
    const std::size_t count = 1 + below(4);
    for (std::size_t i = 0; i < count; ++i) mutateOnce(b);
    return b;
  }
};

[[noreturn]] void usage(const char* what)
{
  std::cerr << "fuzz replay: " << what
            << "\nusage: fuzz_<target> [--mutations N] [--seed S] [--max-input-seconds T] PATH...\n";
  std::exit(2);
}
}  // namespace

int main(int argc, char** argv)
{
  targetName = fs::path(argv[0]).filename().string();
  failurePath = "fuzz-failure-" + targetName + ".bin";
  std::size_t mutations = 0;
  std::uint64_t seed = 1;
  double maxInputSeconds = 5.0;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value of " + arg).c_str());
      return argv[++i];
    };
    if (arg == "--mutations") mutations = std::stoul(value());
    else if (arg == "--seed") seed = std::stoull(value());
    else if (arg == "--max-input-seconds") maxInputSeconds = std::stod(value());
    else if (arg.rfind("--", 0) == 0) usage(("unknown option " + arg).c_str());
    else if (fs::is_directory(arg))
    {
      std::vector<fs::path> inDir;
      for (const auto& entry : fs::directory_iterator(arg))
        if (entry.is_regular_file()) inDir.push_back(entry.path());
      std::sort(inDir.begin(), inDir.end());
      files.insert(files.end(), inDir.begin(), inDir.end());
    }
    else if (fs::is_regular_file(arg)) files.push_back(arg);
    else if (!fs::exists(arg)) std::cout << "fuzz replay: " << arg << " does not exist (no inputs)\n";
    else usage(("not a file or directory: " + arg).c_str());
  }
  if (files.empty()) usage("no input files");

  std::vector<Bytes> corpus;
  for (const auto& f : files) corpus.push_back(readFile(f));

  for (int sig : {SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL}) std::signal(sig, onSignal);

  double slowest = 0;
  std::string slowestName;
  auto runOne = [&](const Bytes& input, const std::string& name) {
    currentData = input.data();
    currentSize = input.size();
    const auto start = std::chrono::steady_clock::now();
    try
    {
      LLVMFuzzerTestOneInput(input.data(), input.size());
    }
    catch (const std::exception& e)
    {
      saveCurrent();
      std::cerr << "fuzz replay: " << name << ": an undocumented exception escaped the target: "
                << e.what() << "\n  input saved as " << failurePath << "\n";
      std::exit(1);
    }
    catch (...)
    {
      saveCurrent();
      std::cerr << "fuzz replay: " << name << ": a non-std exception escaped the target\n"
                << "  input saved as " << failurePath << "\n";
      std::exit(1);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds > slowest) slowest = seconds, slowestName = name;
    if (seconds > maxInputSeconds)
    {
      saveCurrent();
      std::cerr << "fuzz replay: " << name << " took " << seconds << " s (limit "
                << maxInputSeconds << " s)\n  input saved as " << failurePath << "\n";
      std::exit(1);
    }
  };

  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < files.size(); ++i) runOne(corpus[i], files[i].string());
  Mutator mutator{std::mt19937_64(seed), corpus};
  for (std::size_t i = 0; i < mutations; ++i)
    runOne(mutator.next(), "mutation " + std::to_string(i) + " (seed " + std::to_string(seed) + ")");
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << targetName << ": " << files.size() << " files and " << mutations
            << " mutations passed in " << total << " s (slowest input " << slowest << " s: "
            << slowestName << ")\n";
  return 0;
}
