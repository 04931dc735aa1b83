// The CSV tokenizer every reader uses: fields, numbers, gzip, and each kind
// of bad input as one line naming the file, line and column.
#include <gtest/gtest.h>
#include <zlib.h>

#include <zoo/datasets/csv.h>

#include "test_util.h"

using zoo::data::CsvReader;
using zoo::test::error_of;

TEST(Csv, ReadsFieldsNumbersAndIntegers) {
  zoo::test::TempDir dir;
  auto f = dir.write("a.csv", "id,x,name\r\n1,2.5,car\n\n2,-3e2,\"truck\"\n");
  CsvReader r(f);
  EXPECT_EQ(r.header(), (std::vector<std::string>{"id", "x", "name"}));
  EXPECT_EQ(r.require("x"), 1);
  EXPECT_EQ(r.find("y"), -1);
  ASSERT_TRUE(r.next());
  EXPECT_EQ(r.integer(0), 1);
  EXPECT_DOUBLE_EQ(r.number(1), 2.5);
  EXPECT_EQ(r.text(2), "car");
  ASSERT_TRUE(r.next());  // the blank line is skipped
  EXPECT_EQ(r.line(), 4);
  EXPECT_DOUBLE_EQ(r.number(1), -300.0);
  EXPECT_EQ(r.text(2), "truck");
  EXPECT_FALSE(r.next());
}

TEST(Csv, ReadsGzipCompressedFiles) {
  zoo::test::TempDir dir;
  auto path = dir.path / "b.csv.gz";
  gzFile gz = gzopen(path.c_str(), "wb");
  std::string text = "a,b\n";
  for (int i = 0; i < 50000; ++i)
    text += std::to_string(i) + "," + std::to_string(i * 0.5) + "\n";
  gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
  gzclose(gz);
  CsvReader r(path);
  int64_t n = 0;
  double sum = 0;
  while (r.next())
    ++n, sum += r.number(1);
  EXPECT_EQ(n, 50000);
  EXPECT_DOUBLE_EQ(sum, 0.5 * 49999.0 * 50000.0 / 2.0);
}

TEST(Csv, BadInputIsOneLineNamingFileLineAndColumn) {
  zoo::test::TempDir dir;
  auto bad = [&](const std::string& text, const std::function<void(CsvReader&)>& use) {
    auto f = dir.write("bad.csv", text);
    return error_of([&] {
      CsvReader r(f);
      use(r);
    });
  };
  const std::string f = (dir.path / "bad.csv").string();
  auto first_number = [](CsvReader& r) {
    while (r.next())
      r.number(r.require("Local_X"));
  };
  EXPECT_EQ(bad("id,Local_X\n1,2\n2,abc\n", first_number),
            f + ":3: column 'Local_X': expected a number, got 'abc'");
  EXPECT_EQ(bad("id,Local_X\n1,nan\n", first_number),
            f + ":2: column 'Local_X': expected a finite number, got 'nan'");
  EXPECT_EQ(bad("id,Local_X\n1,inf\n", first_number),
            f + ":2: column 'Local_X': expected a finite number, got 'inf'");
  EXPECT_EQ(bad("id,Local_X\n1,\n", first_number),
            f + ":2: column 'Local_X': expected a number, got ''");
  EXPECT_EQ(bad("id,Local_X\n1,2\n3", first_number),
            f + ":3: expected 2 fields like the header, got 1 (truncated last line?)");
  EXPECT_EQ(bad("id,Local_X\n1,2,3\n", first_number),
            f + ":2: expected 2 fields like the header, got 3");
  EXPECT_EQ(bad("", first_number), f + ": empty file (expected a header line)");
  EXPECT_EQ(bad("id;Local_X\n1;2\n", first_number),
            f + ":1: the header has one column; the file looks ';'-separated, expected ','");
  EXPECT_EQ(bad("id,Local_Y\n1,2\n", first_number),
            f + ": missing column 'Local_X' (did you mean 'Local_Y'?)");
  EXPECT_EQ(bad("id,n\n1.5,2\n", [](CsvReader& r) { r.next(), r.integer(0); }),
            f + ":2: column 'id': expected an integer, got '1.5'");
  EXPECT_EQ(error_of([&] { CsvReader r(dir.path / "none.csv"); }),
            (dir.path / "none.csv").string() + ": file not found");
  EXPECT_EQ(error_of([&] { CsvReader r(dir.path); }),
            dir.path.string() + ": is a folder, expected a CSV file");
}
