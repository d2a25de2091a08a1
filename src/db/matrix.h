#pragma once
// A square similarity matrix with model names, and its TSV form
// (`topomatch matrix -o sim.tsv`, read back by `topomatch eval --matrix`).

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace topomatch {

/// values[i * size() + j] is the similarity of model i (query) to model j.
struct SimilarityMatrix {
  std::vector<std::string> names;
  std::vector<double> values;

  std::size_t size() const { return names.size(); }
  double at(std::size_t i, std::size_t j) const { return values[i * names.size() + j]; }
  double& at(std::size_t i, std::size_t j) { return values[i * names.size() + j]; }
};

/// TSV: the first row is an empty cell then the names; each next row is a
/// name then its similarities, printed as the shortest text that reads back
/// to the same double. Names must not contain tabs or newlines (InputError).
void write_matrix_tsv(const SimilarityMatrix& matrix, std::ostream& out);
/// Writes by write_file_safely (common/safe_write.h); "-" is standard output.
/// Throws InputError naming the file if it cannot be written.
void write_matrix_tsv(const SimilarityMatrix& matrix, const std::filesystem::path& path);

/// Parses the TSV form. Checks that the matrix is square, that row names equal
/// column names in order, that names are unique and non-empty and that every
/// value is a finite number, and that there are at most
/// input_limits().max_matrix_models names (--max-matrix, default 20,000).
/// Memory grows with the rows read, never from the header's claim alone.
/// Throws InputError naming `what` and the line.
SimilarityMatrix parse_matrix_tsv(std::istream& in, const std::string& what);
SimilarityMatrix read_matrix_tsv(const std::filesystem::path& path);

}  // namespace topomatch
