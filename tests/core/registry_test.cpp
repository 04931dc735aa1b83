#include <gtest/gtest.h>

#include <zoo/registry.h>

#include "test_util.h"

using zoo::test::error_of;

namespace {

class NamedEncoder : public zoo::Encoder {
 public:
  explicit NamedEncoder(int64_t dim) : dim(dim) {}
  at::Tensor encode(const zoo::Batch&, const zoo::Graph*) override { return {}; }
  int64_t dim;
};

zoo::Registry<zoo::Encoder>::Factory encoder_factory() {
  return [](const zoo::Config& c, const zoo::BuildContext&) {
    return std::make_unique<NamedEncoder>(c.get_int("dim", 16));
  };
}

}  // namespace

TEST(Registry, CreatesByNameWithTheComponentsConfigTable) {
  zoo::Registries r;
  r.encoders.add("graph", encoder_factory(), "pairwise");
  zoo::Config c = zoo::Config::parse("[model.encoder]\nname = 'graph'\ndim = 64\n", "m.toml");
  auto e = r.encoders.create("graph", c.table("model.encoder"), zoo::BuildContext{r, {}});
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(dynamic_cast<NamedEncoder&>(*e).dim, 64);
  EXPECT_EQ(r.encoders.names(), std::vector<std::string>{"graph"});
  EXPECT_EQ(r.encoders.entry("graph").description, "pairwise");
}

TEST(Registry, UnknownNameSuggestsTheClosestAndListsKnown) {
  zoo::Registries r;
  r.encoders.add("graph", encoder_factory());
  r.encoders.add("hypergraph", encoder_factory());
  EXPECT_EQ(error_of([&] {
              r.encoders.create("hypergrph", zoo::Config(), zoo::BuildContext{r, {}});
            }),
            "unknown encoder 'hypergrph' (did you mean 'hypergraph'? known: graph, hypergraph)");
  EXPECT_EQ(error_of([&] {
              r.encoders.create("lstm", zoo::Config(), zoo::BuildContext{r, {}});
            }),
            "unknown encoder 'lstm' (known: graph, hypergraph)");
  EXPECT_EQ(error_of([&] {
              r.models.create("cv", zoo::Config(), zoo::BuildContext{r, {}});
            }),
            "unknown model 'cv' (known: none)");
}

TEST(Registry, RefusesADuplicateName) {
  zoo::Registries r;
  r.encoders.add("graph", encoder_factory());
  std::string e = error_of([&] { r.encoders.add("graph", encoder_factory()); });
  EXPECT_NE(e.find("encoder 'graph'"), std::string::npos) << e;
  EXPECT_NE(e.find("already registered"), std::string::npos) << e;
}

TEST(Registry, MergeIsAllOrNothing) {
  zoo::Registries r;
  r.encoders.add("graph", encoder_factory());
  zoo::Registries other;
  other.models.add("fresh", [](const zoo::Config&, const zoo::BuildContext&) {
    return std::unique_ptr<zoo::Model>();
  });
  other.encoders.add("graph", encoder_factory());
  EXPECT_THROW(r.merge(std::move(other)), zoo::Error);
  EXPECT_FALSE(r.models.has("fresh"));

  zoo::Registries clean;
  clean.encoders.add("hypergraph", encoder_factory());
  r.merge(std::move(clean));
  EXPECT_TRUE(r.encoders.has("hypergraph"));
}

TEST(Registry, FactoryReturningNothingIsAnError) {
  zoo::Registries r;
  r.models.add("empty", [](const zoo::Config&, const zoo::BuildContext&) {
    return std::unique_ptr<zoo::Model>();
  });
  EXPECT_EQ(error_of([&] {
              r.models.create("empty", zoo::Config(), zoo::BuildContext{r, {}});
            }),
            "model 'empty': its factory returned nothing");
}

TEST(Registry, CreatedObjectHoldsItsLibraryUntilDestroyed) {
  zoo::Registries r;
  auto library = std::make_shared<int>(7);  // stands in for a loaded plugin
  std::weak_ptr<int> watch = library;
  zoo::Registry<zoo::Encoder>::Entry entry{library, encoder_factory(), "", "test", {}};
  r.encoders.add_entry("graph", std::move(entry));
  library.reset();
  auto object = r.encoders.create("graph", zoo::Config(), zoo::BuildContext{r, {}});
  r.encoders.entries().clear();   // the registry lets go ...
  EXPECT_FALSE(watch.expired());  // ... the object still holds the library
  object.reset();
  EXPECT_TRUE(watch.expired());
}
