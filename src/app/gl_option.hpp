#pragma once
// `--gl auto|egl|osmesa` of every rendering command; its default comes from VOXBENCH_GL.
#include <CLI/CLI.hpp>

#include <map>
#include <string>

#include "voxbench/render/context.hpp"

namespace voxbench::app {

/// Adds `--gl` to `cmd`, stored in `backend` (auto: EGL, else OSMesa).
inline void addGlOption(CLI::App* cmd, render::ContextBackend& backend) {
  static const std::map<std::string, render::ContextBackend> kNames{
      {"auto", render::ContextBackend::kAuto},
      {"egl", render::ContextBackend::kEgl},
      {"osmesa", render::ContextBackend::kOsMesa}};
  cmd->add_option("--gl", backend, "GL backend: auto (EGL, else OSMesa), egl or osmesa")
      ->transform(CLI::CheckedTransformer(kNames))
      ->envname("VOXBENCH_GL")
      ->default_str("auto");
}

/// The options of createContext() for a command's `--gl` choice.
inline render::ContextOptions glContextOptions(render::ContextBackend backend) {
  render::ContextOptions o;
  o.backend = backend;
  return o;
}

}  // namespace voxbench::app
