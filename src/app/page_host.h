// The app's side of the page API (wasm_bindings/page_api.h): loads into the app state, and answers state()
// and report() from it. A failed load records its error and leaves the model shown as it was.
#pragma once
#include "app/app_state.h"
#include "wasm_bindings/page_api.h"

namespace sky::app {

class AppPageHost final : public web::PageHost {
 public:
  explicit AppPageHost(AppState& state) : state_(state) {}
  void beginLoad(const std::string& fileName) override;
  std::string load(web::LoadRequest request) override;
  std::string state() const override;
  std::string report() const override;
  std::string panels() const override;
  std::string exportFile(const std::string& format, web::ExportedFile& file) const override;

 private:
  AppState& state_;
};

const char* stageName(Stage stage);

}  // namespace sky::app
