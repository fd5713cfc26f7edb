// SPDX-License-Identifier: MIT
#include "window_png.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include "formwork/error.h"

namespace formwork::render {

namespace fs = std::filesystem;

void RequireWritableTarget(const std::string& path) {
  const fs::path target(path);
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code error;
  if (!fs::is_directory(directory, error)) {
    throw Error(path, fmt::format("the folder '{}' does not exist", directory.string()));
  }
}

void WriteWindowPng(vtkRenderWindow* window, const std::string& path) {
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();  // the back buffer holds the frame just rendered offscreen
  grab->Update();
  const fs::path target(path);
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  static std::atomic<int> counter{0};
  const fs::path temporary = directory / fmt::format(".{}.tmp-{}-{}.png", target.stem().string(),
                                                     ::getpid(), counter++);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(temporary.string().c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::error_code error;
  if (writer->GetErrorCode() != 0 || !fs::exists(temporary, error)) {
    fs::remove(temporary, error);
    throw Error(path, "cannot write the PNG file");
  }
  fs::rename(temporary, target, error);
  if (error) {
    fs::remove(temporary, error);
    throw Error(path, "cannot move the written file into place: " + error.message());
  }
}

}  // namespace formwork::render
