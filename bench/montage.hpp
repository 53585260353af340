// A labelled montage PNG of image files (python3-matplotlib, via plot.hpp): a grid with a
// title per column, a label per row and a caption under each cell.
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "plot.hpp"

namespace fsw::bench {

struct MontageCell {
    std::string path, caption;  // empty path: an empty cell
};

// cells[row][column]; rowLabels.size() rows, columnTitles.size() columns.
inline bool writeMontage(const std::string& png, const std::string& title,
                         const std::vector<std::string>& rowLabels,
                         const std::vector<std::string>& columnTitles,
                         const std::vector<std::vector<MontageCell>>& cells) {
    std::ostringstream f;
    f << "row,column,row_label,column_title,path,caption\n";
    auto clean = [](std::string s) {
        for (char& c : s)
            if (c == ',' || c == '\n') c = ' ';
        return s;
    };
    for (std::size_t r = 0; r < cells.size(); ++r)
        for (std::size_t c = 0; c < cells[r].size(); ++c)
            f << r << "," << c << "," << clean(rowLabels[r]) << "," << clean(columnTitles[c]) << ","
              << clean(cells[r][c].path) << "," << clean(cells[r][c].caption) << "\n";
    return plotPng(png, f.str(), R"PY(import matplotlib.image as mpimg
rows = list(csv.DictReader(open(sys.argv[1])))
nr = max(int(r["row"]) for r in rows) + 1
nc = max(int(r["column"]) for r in rows) + 1
fig, axes = plt.subplots(nr, nc, figsize=(2.3 * nc, 2.5 * nr), squeeze=False)
for ax in axes.flat:
    ax.set_xticks([]); ax.set_yticks([])
    for s in ax.spines.values(): s.set_visible(False)
for r in rows:
    ax = axes[int(r["row"])][int(r["column"])]
    if r["path"]:
        ax.imshow(mpimg.imread(r["path"]), interpolation="nearest")
    ax.set_xlabel(r["caption"], fontsize=7)
    if int(r["row"]) == 0: ax.set_title(r["column_title"], fontsize=8)
    if int(r["column"]) == 0: ax.set_ylabel(r["row_label"], fontsize=8)
fig.suptitle(sys.argv[3], fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110))PY",
                   {title});
}

}  // namespace fsw::bench
