#include <dlfcn.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>

#include <zoo/plugin_loader.h>
#include <zoo/version.h>

#include "test_util.h"

namespace fs = std::filesystem;
using zoo::test::error_of;

namespace {

fs::path fixture(const std::string& name) {
  return fs::path(ZOO_TEST_FIXTURES) / name / ("libzoo_" + name + ".so");
}

// Whether the dynamic linker still has `file` mapped in this process.
bool is_loaded(const fs::path& file) {
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (handle) ::dlclose(handle);
  return handle != nullptr;
}

zoo::Batch small_batch() {
  zoo::Batch b = zoo::Batch::empty(1, 3, 4);
  b.history = torch::arange(1 * 9 * 3 * 4, torch::kFloat).view({1, 9, 3, 4});
  b.history_mask.fill_(true);
  b.agent_mask.fill_(true);
  return b;
}

}  // namespace

TEST(Loader, LoadsAPluginAndRegistersItsComponents) {
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  const zoo::PluginInfo* info = loader.load_file(fixture("fixture_good"));
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->name, "fixture-good");
  EXPECT_EQ(info->version, "1.2.3");
  EXPECT_EQ(info->torch_version, TORCH_VERSION);
  EXPECT_EQ(info->abi_version, ZOO_PLUGIN_ABI_VERSION);
  ASSERT_EQ(info->components.size(), 1u);
  EXPECT_EQ(info->components[0],
            std::make_pair(std::string("model"), std::string("fixture-offset")));
  EXPECT_TRUE(r.models.has("fixture-offset"));
  EXPECT_NE(r.models.entry("fixture-offset").origin.find("fixture-good"), std::string::npos);
  // The same file again is skipped, not an error.
  EXPECT_EQ(loader.load_file(fixture("fixture_good")), nullptr);
  EXPECT_EQ(loader.plugins().size(), 1u);
}

// Two files of one plugin name on the path are an error naming both (which
// of them would run is not for a user to guess); the same file twice is not.
TEST(Loader, TwoPluginFilesOfOneNameAreAnErrorNamingBoth) {
  zoo::test::TempDir dir;
  const fs::path copy = dir.path / "libzoo_fixture_good_copy.so";
  fs::copy_file(fixture("fixture_good"), copy);
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  ASSERT_NE(loader.load_file(fixture("fixture_good")), nullptr);
  EXPECT_EQ(loader.load_file(fixture("fixture_good")), nullptr);  // the same file: skipped
  EXPECT_EQ(error_of([&] { loader.load_file(copy); }),
            "plugin 'fixture-good' is found twice: " + fixture("fixture_good").string() + " and " +
                copy.string() + "; remove or rename one (the name is set in its ZOO_PLUGIN line)");
  EXPECT_EQ(loader.plugins().size(), 1u);
}

TEST(Loader, MissingFile) {
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  EXPECT_EQ(error_of([&] { loader.load_file("/nonexistent/libzoo_x.so"); }),
            "plugin /nonexistent/libzoo_x.so: file not found");
  EXPECT_EQ(error_of([&] { loader.load("/nonexistent/plugins"); }),
            "plugin path /nonexistent/plugins: no such file or folder");
}

TEST(Loader, FileThatIsNotASharedLibrary) {
  zoo::test::TempDir dir;
  fs::path text = dir.write("libzoo_fake.so", "this is text, not ELF\n");
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  EXPECT_EQ(error_of([&] { loader.load_file(text); }),
            "plugin " + text.string() + ": not a shared library (no ELF header)");
  // An ELF file that is no loadable library (a truncated copy of one).
  std::ifstream in(fixture("fixture_good"), std::ios::binary);
  std::string head(64, '\0');
  in.read(head.data(), 64);
  fs::path broken = dir.write("libzoo_broken.so", head);
  std::string e = error_of([&] { loader.load_file(broken); });
  EXPECT_EQ(e.rfind("plugin " + broken.string() + ": cannot be loaded as a shared library: ", 0),
            0u)
      << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Loader, SharedLibraryWithoutTheZooEntry) {
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  fs::path lib = fs::path(ZOO_TEST_FIXTURES) / "no_entry" / "libfixture_no_entry.so";
  EXPECT_EQ(error_of([&] { loader.load_file(lib); }),
            "plugin " + lib.string() +
                ": a shared library without the zoo plugin entry 'zoo_plugin' (not a zoo plugin, "
                "or built without ZOO_PLUGIN)");
  fs::path libz = "/usr/lib/x86_64-linux-gnu/libz.so.1";
  if (fs::exists(libz)) {
    EXPECT_THROW(loader.load_file(libz), zoo::Error);
  }
}

TEST(Loader, RefusesAnotherAbiBeforeRegisteringAnything) {
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  fs::path lib = fixture("fixture_wrong_abi");
  // The fixture's register function aborts: reaching it would kill the test.
  EXPECT_EQ(error_of([&] { loader.load_file(lib); }),
            "plugin " + lib.string() + ": built for zoo plugin ABI " +
                std::to_string(ZOO_PLUGIN_ABI_VERSION + 998) + ", this zoo has ABI " +
                std::to_string(ZOO_PLUGIN_ABI_VERSION) + "; rebuild the plugin against this zoo");
  EXPECT_TRUE(loader.plugins().empty());
}

TEST(Loader, RefusesAnotherLibTorchBeforeRegisteringAnything) {
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  fs::path lib = fixture("fixture_wrong_torch");
  EXPECT_EQ(
      error_of([&] { loader.load_file(lib); }),
      "plugin " + lib.string() +
          " ('fixture-wrong-torch'): built with LibTorch 0.0.0-other, this zoo uses LibTorch " +
          TORCH_VERSION + "; rebuild the plugin");
}

TEST(Loader, TwoPluginsRegisteringTheSameNameIsAnErrorThatAddsNothing) {
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  loader.load_file(fixture("fixture_good"));
  std::string e = error_of([&] { loader.load_file(fixture("fixture_twin")); });
  EXPECT_EQ(e, "plugin 'fixture-twin' (" + fixture("fixture_twin").string() +
                   ") registers model 'fixture-offset', which plugin 'fixture-good' (" +
                   fixture("fixture_good").string() + ") already registered");
  EXPECT_FALSE(r.models.has("fixture-twin-only"));
  EXPECT_EQ(loader.plugins().size(), 1u);
}

TEST(Loader, SearchPathOrderIsCliThenEnvironmentThenInstall) {
  ::setenv("ZOO_PLUGIN_PATH", "/env/a::/env/b", 1);
  auto path = zoo::PluginLoader::search_path({"/cli/x"});
  ::unsetenv("ZOO_PLUGIN_PATH");
  ASSERT_EQ(path.size(), 4u);
  EXPECT_EQ(path[0], "/cli/x");
  EXPECT_EQ(path[1], "/env/a");
  EXPECT_EQ(path[2], "/env/b");
  EXPECT_EQ(path[3], zoo::PluginLoader::installed_plugin_dir());
  EXPECT_EQ(path[3].filename(), "plugins");
}

TEST(Loader, LoadsEveryPluginOfAFolder) {
  zoo::Registries r;
  zoo::PluginLoader loader(r);
  loader.load(fixture("fixture_good").parent_path());
  EXPECT_TRUE(r.models.has("fixture-offset"));
}

TEST(Loader, LibraryStaysLoadedWhileAnObjectItMadeIsAlive) {
  const fs::path lib = fixture("fixture_good");
  std::shared_ptr<zoo::Model> model;
  {
    auto registries = std::make_unique<zoo::Registries>();
    auto loader = std::make_unique<zoo::PluginLoader>(*registries);
    loader->load_file(lib);
    model = registries->create_model(
        zoo::Config::parse("[model]\nname = 'fixture-offset'\n", "m.toml"), zoo::WindowSpec{});
    loader.reset();  // the loader goes first ...
    registries.reset();
  }
  ASSERT_TRUE(is_loaded(lib));  // ... the model keeps its library mapped
  zoo::Batch batch = small_batch();
  zoo::Prediction p = model->predict(batch, {});  // plugin code runs
  p.validate(batch);
  // Target's last position (x = 8, y = 9) plus the fixture's offset 0.5.
  EXPECT_FLOAT_EQ(p.point[0][0][3][0].item<float>(), 8.5f);
  EXPECT_FLOAT_EQ(p.point[0][0][3][1].item<float>(), 9.5f);
  EXPECT_EQ(model->module()->parameters().size(), 1u);
  p = zoo::Prediction();
  model.reset();
  EXPECT_FALSE(is_loaded(lib));  // and the last object lets it go
}
