// Fuzzes parse_genes(), the reader of a genes file (`simulate --genes FILE`):
// 34 numbers, whitespace or comma separated.
//
// Expected outcomes: a chromosome, or InputError. A finding: any other
// exception, a crash, a sanitizer report or a hang; or a chromosome with a
// gene that is not finite, or one that does not read back bit for bit when
// written with format_number() (the project's shortest round-trip printer).
#include <cmath>
#include <string>
#include <string_view>

#include "core/genes_file.hpp"
#include "core/numbers.hpp"
#include "fuzz_support.hpp"

using deburr::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = deburr::fuzz::unless_refused(
      [&] { return deburr::parse_genes(deburr::fuzz::text_of(data, size), "fuzz.genes"); });
  if (!parsed) return 0;
  const deburr::Genes& genes = *parsed;
  std::string printed;
  for (double g : genes) {
    check(std::isfinite(g), "every gene is finite");
    printed += deburr::format_number(g) + " ";
  }
  const deburr::Genes again = deburr::parse_genes(printed, "printed.genes");
  for (int i = 0; i < deburr::kGeneCount; ++i) {
    check(std::signbit(again[i]) == std::signbit(genes[i]) && again[i] == genes[i],
          "printed genes read back bit for bit");
  }
  return 0;
}
