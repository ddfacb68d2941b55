#pragma once
// Each subcommand registers itself on the app and returns the function that runs it.
#include <CLI/CLI.hpp>
#include <functional>

namespace meshemd::cli {

using Runner = std::function<int()>;

Runner register_info(CLI::App& app);
Runner register_signal(CLI::App& app);
Runner register_reconstruct(CLI::App& app);
Runner register_decompose(CLI::App& app);
Runner register_filter(CLI::App& app);
Runner register_transfer(CLI::App& app);
Runner register_features(CLI::App& app);
Runner register_noise(CLI::App& app);
Runner register_compare(CLI::App& app);
Runner register_denoise(CLI::App& app);
Runner register_generate(CLI::App& app);
Runner register_subdivide(CLI::App& app);
Runner register_render(CLI::App& app);
Runner register_view(CLI::App& app);

}  // namespace meshemd::cli
