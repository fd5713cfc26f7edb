// SPDX-License-Identifier: MIT
// Writing a file so that readers see either the old contents or the complete new ones, never a
// partial file: the data goes to a temporary file beside the target, which is then renamed over
// it (rename within one folder is atomic on POSIX file systems).
#pragma once

#include <functional>
#include <string>

namespace formwork {

/// Calls `write(temporary_path)`, which must create and fill the file at `temporary_path`,
/// then renames that file to `path`, replacing any existing file. The temporary lives in the
/// folder of `path` (so the rename stays on one file system) and is named
/// ".<stem>.tmp-<pid>-<n><extension>": it keeps the extension of `path`, for writers that pick
/// the format by it (OpenMesh). If `write` throws, or returns without creating the file, or the
/// rename fails, the temporary is removed and `path` is left as it was.
///
/// Throws formwork::Error "<path>: <problem>" when the folder of `path` does not exist, when
/// `write` created no file, or when the rename fails; exceptions thrown by `write` propagate
/// unchanged (they should name `path`, not the temporary). Does not check whether `path`
/// exists: refusing to overwrite is the caller's policy. Thread safe: concurrent calls use
/// distinct temporaries.
void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write);

}  // namespace formwork
