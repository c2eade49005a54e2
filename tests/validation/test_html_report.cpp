// report.html (markdown_to_html): a plot is inlined from the report's own folder, by the file name
// pumpsim gave it, whatever text (data) stands before the link.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "validation/html_report.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("HTML report: an image inlines only a plot of its folder, named as pumpsim names plots",
          "[validation][report]") {
  const fs::path root = fs::temp_directory_path() / ("pumpsim-html-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "report");
  std::ofstream(root / "report" / "loss_vs_flow_B1.svg") << "<?xml version=\"1.0\"?>\n<svg>the B1 plot</svg>\n";
  std::ofstream(root / "outside.svg") << "<svg>a file outside the report</svg>\n";
  const std::string folder = (root / "report").string();

  CHECK_THAT(pumpsim::markdown_to_html("![B1](loss_vs_flow_B1.svg)\n", "t", folder), Contains("<svg>the B1 plot</svg>"));
  // A mix id holding "](" before the link: the link is the line's last one.
  CHECK_THAT(pumpsim::markdown_to_html("![x](y](loss_vs_flow_B1.svg)\n", "t", folder), Contains("<svg>the B1 plot</svg>"));
  // A path out of the folder is not read.
  const std::string out = pumpsim::markdown_to_html("![x](../outside.svg)\n", "t", folder);
  CHECK_THAT(out, !Contains("a file outside the report"));
  CHECK_THAT(out, Contains("not inlined"));
  fs::remove_all(root);
}
