#pragma once
// Readers for published Lafortune fits kept as CSV tables (../shared/data/brdf, see its
// README): the one-lobe fits of MERL materials by Ngan, Durand & Matusik 2005 ("ngan" form
// and its derived "classic" rewriting), and pbrt-v1's three-lobe fits (Lafortune et al. 1997).
// The data stays outside the repository; tests and benchmarks read it when present.
#include <string>
#include <vector>

#include <inkmat/material/lafortune.h>

namespace inkmat {

struct NamedBrdf {
  std::string name;
  LafortuneParams params;
};

/// ngan2005_merl_lafortune_1lobe.csv → ngan-form parameters.
std::vector<NamedBrdf> load_ngan_fits(const std::string& csv_path);
/// ngan2005_merl_lafortune_1lobe_unnormalized.csv → classic-form parameters (per channel).
std::vector<NamedBrdf> load_ngan_classic_fits(const std::string& csv_path);
/// lafortune1997_pbrtv1_3lobe.csv → classic three-lobe parameters (rows R, G, B per material).
std::vector<NamedBrdf> load_pbrt_3lobe_fits(const std::string& csv_path);

}  // namespace inkmat
