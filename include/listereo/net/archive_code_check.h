#pragma once
/// @file Refusing model files that would run code when loaded.
///
/// A torch::serialize archive is a TorchScript zip: beside the tensors (data/N) and the pickled
/// values (data.pkl) it holds Python-like class definitions under code/, and loading it runs any
/// method those classes define (a planted `__setstate__` runs at load, before any digest can be
/// checked). The archives this package writes (OutputArchive: modules of attributes) define no
/// method at all: each code/ entry is a class header and attribute declarations. So a file is
/// accepted only when every entry is one this package writes and every code/ line has one of the
/// shapes OutputArchive writes; a `def`, a decorator or any other statement is refused before
/// LibTorch reads the archive.

#include <cstddef>
#include <string>

namespace listereo::net {

/// Empty, or why the archive in `bytes` is refused: not a zip, an entry this package never writes,
/// or a code/ line that is not a declaration (the entry, the line number and its first characters).
/// `what` names the file in the message ("checkpoint model.pt").
std::string archiveCodeProblem(const void* bytes, std::size_t size, const std::string& what);

}  // namespace listereo::net
