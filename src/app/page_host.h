// The app's side of the page API (wasm_bindings/page_api.h): takes the job's state and finished designs
// from the shell, and answers params(), setParams() and panels() from the app state. A design that cannot be
// shown leaves the previous one on screen.
#pragma once
#include "app/app_state.h"
#include "wasm_bindings/page_api.h"

namespace sky::app {

class AppPageHost final : public web::PageHost {
 public:
  explicit AppPageHost(AppState& state) : state_(state) {}
  void setJob(const std::string& jobJson) override;
  std::string showDesign(web::Bytes scene, const std::string& reportJson) override;
  std::string params() const override;
  std::string setParams(const std::string& objectJson) override;
  std::string panels() const override;

 private:
  AppState& state_;
};

}  // namespace sky::app
