#pragma once
// The command line's side of the front door (meshemd/operations/parameters.h): one flag per
// declared parameter, --kebab-case of its name, and the values given handed to the library as
// text, in the order given. The library parses and checks them, so the CLI, Python and the
// viewer accept and refuse the same values with the same words.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "meshemd/operations/parameters.h"

namespace meshemd::cli {

// "--noise-factor" for "noise_factor".
std::string flag_of(const std::string& name);

struct ParameterFlags {
  struct Flag {
    const Parameter* parameter;
    CLI::Option* option;
    std::vector<std::string> values;
    bool negated = false;  // --no-NAME: a flag that is on by default
    bool set = false;      // a bare flag given
  };
  std::vector<Flag> flags;
  CLI::App* command = nullptr;
};

// Adds one flag per parameter (except those named in `skip`, which the command declares itself).
// A Flag parameter that is on by default is --no-NAME, off by default --NAME, and one whose
// default a preset sets takes on|off. A parameter of vertex indices takes a vertex-list FILE
// (`also_indices`: a keyword or a FILE).
std::shared_ptr<ParameterFlags> add_parameters(CLI::App* cmd, const std::vector<Parameter>& parameters,
                                               const std::vector<std::string>& skip = {});

// The arguments given, in the order given (vertex-list files read into indices).
Arguments arguments_of(const ParameterFlags& flags);
// The files the flags name (vertex lists): inputs of the command, never written.
std::vector<std::string> files_of(const ParameterFlags& flags);

// "--noise-factor must be ..." for the library's InvalidArgument on noise_factor.
std::string cli_message(const InvalidArgument& e);

}  // namespace meshemd::cli
