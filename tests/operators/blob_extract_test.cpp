// blob.extract: the features of synthetic shapes (disc, axis-aligned and rotated rectangles and
// ellipses, single pixels and lines), size filters and max_blobs, a sort order that does not
// depend on OpenCV's thread count, the run-based labelling equal to connectedComponentsWithStats
// and cv::moments on random masks (4- and 8-connectivity), and realsize of a board of known area standing on the floor,
// rendered through the robot's camera geometry.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "operator_test_support.hpp"
#include "operators/blob/run_components.hpp"
#include "robot/camera_geometry.hpp"

namespace fovea::testing {
namespace {

constexpr double kPi = std::numbers::pi;

Blobs extract(const Masks& masks, json params = json::object()) {
  NodeHarness h(builtin_registry(), "blob.extract", std::move(params));
  h.push("masks", masks);
  EXPECT_TRUE(h.step()) << h.error();
  const Blobs* b = h.out<Blobs>("blobs");
  return b ? *b : Blobs{};
}

cv::Mat blank(int w = 320, int h = 240) { return cv::Mat(h, w, CV_8UC1, cv::Scalar(0)); }

Blob only_blob(const cv::Mat& mask, const std::string& name = "red") {
  const Blobs b = extract({{name, mask}}, {{"min_size", 1}});
  EXPECT_EQ(b.size(), 1u);
  return b.empty() ? Blob{} : b[0];
}

TEST(BlobExtract, DiscIsRoundAndFillsFourOverPi) {
  cv::Mat m = blank();
  cv::circle(m, {160, 120}, 80, 255, cv::FILLED, cv::LINE_8);
  const Blob b = only_blob(m);
  EXPECT_EQ(b.color, "red");
  EXPECT_EQ(b.bbox, (std::array<int, 4>{80, 40, 161, 161}));
  EXPECT_EQ(b.size, cv::countNonZero(m));
  EXPECT_NEAR(b.size, kPi * 80 * 80, 0.02 * kPi * 6400);
  EXPECT_NEAR(b.centroid[0], 160, 1e-9);  // symmetric raster
  EXPECT_NEAR(b.centroid[1], 120, 1e-9);
  EXPECT_NEAR(b.eccentricity, 1, 0.01);
  EXPECT_NEAR(b.fill, 4 / kPi, 0.03);
  EXPECT_FALSE(b.realsize);
}

TEST(BlobExtract, AxisAlignedRectangle) {
  cv::Mat m = blank();
  m(cv::Rect(10, 30, 40, 10)).setTo(255);
  const Blob b = only_blob(m);
  EXPECT_EQ(b.size, 400);
  EXPECT_EQ(b.bbox, (std::array<int, 4>{10, 30, 40, 10}));
  EXPECT_DOUBLE_EQ(b.centroid[0], 29.5);
  EXPECT_DOUBLE_EQ(b.centroid[1], 34.5);
  EXPECT_NEAR(b.eccentricity, 4, 1e-9);  // unit-square pixels: exactly w / h
  EXPECT_NEAR(b.theta, 0, 1e-12);
  EXPECT_DOUBLE_EQ(b.fill, 1);
  m.setTo(0);
  m(cv::Rect(10, 30, 10, 40)).setTo(255);  // upright: the major axis along y
  EXPECT_NEAR(only_blob(m).theta, kPi / 2, 1e-12);
}

TEST(BlobExtract, RotatedEllipseGivesItsAngle) {
  for (double deg : {30.0, -45.0, 70.0}) {
    cv::Mat m = blank();
    // cv::ellipse turns clockwise on screen, towards +y: the sign theta uses.
    cv::ellipse(m, {160, 120}, {60, 15}, deg, 0, 360, 255, cv::FILLED, cv::LINE_8);
    const Blob b = only_blob(m);
    EXPECT_NEAR(b.theta, deg * kPi / 180, 0.01) << deg;
    EXPECT_NEAR(b.eccentricity, 4, 0.1) << deg;
    EXPECT_GT(b.fill, 1) << deg;
  }
}

TEST(BlobExtract, SinglePixelsAndLinesHaveFiniteFeatures) {
  cv::Mat m = blank(40, 40);
  m.at<uchar>(5, 7) = 255;
  Blob b = only_blob(m);
  EXPECT_EQ(b.size, 1);
  EXPECT_DOUBLE_EQ(b.eccentricity, 1);
  EXPECT_DOUBLE_EQ(b.theta, 0);
  EXPECT_DOUBLE_EQ(b.fill, 1);
  m.setTo(0);
  m(cv::Rect(20, 3, 1, 7)).setTo(255);  // collinear: m00 of the line would be 0 for cv::moments
  b = only_blob(m);
  EXPECT_NEAR(b.eccentricity, 7, 1e-9);
  EXPECT_NEAR(b.theta, kPi / 2, 1e-12);
  m.setTo(0);
  cv::line(m, {2, 2}, {12, 12}, 255, 1, cv::LINE_8);  // diagonal, 11 pixels
  b = only_blob(m);
  EXPECT_NEAR(b.theta, kPi / 4, 1e-9);
  EXPECT_TRUE(std::isfinite(b.eccentricity));
  EXPECT_GT(b.eccentricity, 10);
}

TEST(BlobExtract, SizeFiltersAndMaxBlobsLargestFirst) {
  cv::Mat red = blank(), blue = blank();
  red(cv::Rect(0, 0, 10, 10)).setTo(255);     // 100
  red(cv::Rect(50, 0, 5, 5)).setTo(255);      // 25
  red(cv::Rect(100, 0, 2, 2)).setTo(255);     // 4
  blue(cv::Rect(0, 100, 20, 10)).setTo(255);  // 200
  blue(cv::Rect(50, 100, 7, 7)).setTo(255);   // 49
  const Masks masks{{"red", red}, {"blue", blue}};
  Blobs b = extract(masks, {{"min_size", 1}});
  ASSERT_EQ(b.size(), 5u);
  std::vector<double> sizes;
  for (const auto& x : b) sizes.push_back(x.size);
  EXPECT_EQ(sizes, (std::vector<double>{200, 100, 49, 25, 4}));
  EXPECT_EQ(b[0].color, "blue");
  b = extract(masks, {{"min_size", 5}, {"max_size", 150}});
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].size, 100);
  EXPECT_EQ(b[2].size, 25);
  b = extract(masks, {{"min_size", 1}, {"max_blobs", 2}});
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[1].size, 100);
  // The default minimum is 20 pixels; an empty mask gives nothing.
  EXPECT_EQ(extract(masks).size(), 4u);
  EXPECT_TRUE(extract({{"red", blank()}, {"none", cv::Mat()}}).empty());
}

TEST(BlobExtract, EdgeMarginDropsBlobsCutByTheImageBorder) {
  cv::Mat m = blank();                          // 320 x 240
  m(cv::Rect(0, 50, 10, 10)).setTo(255);        // touches the left edge
  m(cv::Rect(100, 230, 10, 10)).setTo(255);     // touches the bottom edge (rows 230..239)
  m(cv::Rect(308, 100, 10, 10)).setTo(255);     // 2 pixels from the right edge (columns 308..317)
  m(cv::Rect(150, 100, 12, 12)).setTo(255);     // inside
  EXPECT_EQ(extract({{"red", m}}).size(), 4u);  // default 0: all kept
  Blobs b = extract({{"red", m}}, {{"edge_margin", 1}});
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].bbox, (std::array<int, 4>{150, 100, 12, 12}));
  EXPECT_EQ(b[1].bbox, (std::array<int, 4>{308, 100, 10, 10}));
  b = extract({{"red", m}}, {{"edge_margin", 2}});
  ASSERT_EQ(b.size(), 2u);  // 2 pixels away is not within 2 pixels
  b = extract({{"red", m}}, {{"edge_margin", 3}});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].size, 144);
  // Cut blobs are dropped before max_blobs picks the largest: they take no place.
  b = extract({{"red", m}}, {{"edge_margin", 3}, {"max_blobs", 1}});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].size, 144);
}

TEST(BlobExtract, FootRowsDropBlobsStandingBehindAnotherColour) {
  cv::Mat yellow = blank(), blue = blank();
  yellow(cv::Rect(100, 40, 40, 30)).setTo(255);  // rows 40..69: the top of something behind
  blue(cv::Rect(90, 72, 60, 80)).setTo(255);     // from row 72, in front of its foot
  yellow(cv::Rect(200, 40, 20, 20)).setTo(255);  // free standing: floor under it
  blue(cv::Rect(195, 75, 30, 10)).setTo(255);    // 15 rows further down: not its foot
  const Masks masks{{"yellow", yellow}, {"blue", blue}};
  EXPECT_EQ(extract(masks).size(), 4u);  // default 0: off
  Blobs b = extract(masks, {{"foot_rows", 4}});
  ASSERT_EQ(b.size(), 3u);
  for (const auto& x : b) EXPECT_NE(x.bbox, (std::array<int, 4>{100, 40, 40, 30})) << "the hidden one is dropped";
  EXPECT_EQ(extract(masks, {{"foot_rows", 2}}).size(), 4u);  // the gap of 2 rows is not reached
  // Another colour touching less than a third of the width (a bottle's neck under a block's
  // corner) does not hide the foot; a third does, when the foot shows nowhere beside it: a
  // trashcan narrowing down, behind a lid that runs under its whole bottom row.
  cv::Mat red = blank(), green = blank();
  for (int y = 40; y < 70; ++y) red.row(y).colRange(100 + (y - 40) / 3, 140 - (y - 40) / 3).setTo(255);
  green(cv::Rect(114, 70, 12, 5)).setTo(255);  // under 12 of the 40 columns
  EXPECT_EQ(extract({{"red", red}, {"green", green}}, {{"foot_rows", 4}, {"min_size", 1}}).size(), 2u);
  green(cv::Rect(95, 60, 50, 15)).setTo(255);  // from row 60 on: under the flat bottom and the sides above it
  green.setTo(0, red);
  EXPECT_EQ(extract({{"red", red}, {"green", green}}, {{"foot_rows", 4}, {"min_size", 1}}).size(), 1u);
}

TEST(BlobExtract, FootRowsKeepAWholeObjectWhoseFootShowsBesideTheContact) {
  // A yellow box (columns 100..139, rows 40..79) with a nearer blue block's corner under its
  // left half (columns 90..119 from row 81): the right half comes down to the floor, so the
  // lowest row is the object's own foot and only a corner of it is hidden; kept.
  cv::Mat yellow = blank(), blue = blank();
  yellow(cv::Rect(100, 40, 40, 40)).setTo(255);
  blue(cv::Rect(90, 81, 30, 40)).setTo(255);
  const auto yellows = [&] {
    int n = 0;
    for (const auto& b : extract({{"yellow", yellow}, {"blue", blue}}, {{"foot_rows", 4}})) n += b.color == "yellow";
    return n;
  };
  EXPECT_EQ(yellows(), 1);
  // A corner poking up under the middle of the foot: both sides still come down; kept.
  blue = blank();
  blue(cv::Rect(108, 81, 24, 40)).setTo(255);
  EXPECT_EQ(yellows(), 1);
  // Under all but one column at the right side: the foot shows in too few columns; dropped.
  blue = blank();
  blue(cv::Rect(90, 81, 49, 40)).setTo(255);
  EXPECT_EQ(yellows(), 0);
}

TEST(BlobExtract, FootRowsLookUnderEachColumnsLowestPixel) {
  // An L: a post (columns 100..115, rows 40..79) and an arm (columns 100..139, rows 40..49).
  // Under the arm's columns the blob ends at row 49; another colour at rows 80..83 there lies 30
  // rows under it, not at its foot, though it is right under the bounding box.
  cv::Mat yellow = blank(), blue = blank();
  yellow(cv::Rect(100, 40, 16, 40)).setTo(255);
  yellow(cv::Rect(100, 40, 40, 10)).setTo(255);
  blue(cv::Rect(118, 80, 22, 4)).setTo(255);
  const Masks masks{{"yellow", yellow}, {"blue", blue}};
  const auto yellows = [&] {
    int n = 0;
    for (const auto& b : extract(masks, {{"foot_rows", 4}, {"min_size", 1}})) n += b.color == "yellow";
    return n;
  };
  EXPECT_EQ(yellows(), 1);
  // Under the post's foot it is hidden: the post's 16 of the blob's 40 columns touch.
  blue(cv::Rect(96, 80, 20, 4)).setTo(255);
  EXPECT_EQ(yellows(), 0);
}

TEST(BlobExtract, FootRowsKeepAWholeObjectStandingOnAnothersTopInTheImage) {
  // A ball-like yellow blob whose round underside (half an ellipse, rows 70..78) touches the
  // straight top edge of a blue block in front at row 79 over most of its width: the foot is
  // its own (it bulges down below the chord of the touched columns) and the blob is kept.
  cv::Mat yellow = blank(), blue = blank();
  yellow(cv::Rect(100, 40, 41, 31)).setTo(255);
  cv::ellipse(yellow, {120, 70}, {20, 8}, 0, 0, 180, cv::Scalar(255), cv::FILLED);
  blue(cv::Rect(90, 79, 70, 40)).setTo(255);
  const auto yellows = [](const cv::Mat& y, const cv::Mat& b) {
    int n = 0;
    for (const auto& x : extract({{"yellow", y}, {"blue", b}}, {{"foot_rows", 4}})) n += x.color == "yellow";
    return n;
  };
  EXPECT_EQ(yellows(yellow, blue), 1);
  // The same box behind a blue cylinder whose top rim bulges up into it: the yellow blob ends
  // where the rim begins, its bottom lies above the chord: hidden, dropped.
  cv::Mat behind = blank(), rim = blank();
  behind(cv::Rect(100, 40, 41, 41)).setTo(255);
  cv::ellipse(rim, {120, 88}, {26, 14}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  rim(cv::Rect(94, 88, 53, 40)).setTo(255);
  behind.setTo(0, rim);
  EXPECT_EQ(yellows(behind, rim), 0);
}

TEST(BlobExtract, SideColsDropABlobWhoseSideANearerObjectHides) {
  // A red sliver (columns 143..162, rows 60..109) beside a yellow trashcan (columns 100..139,
  // rows 40..159) with a 3-column gap (its dark limb): the trashcan's foot is lower, so it is
  // nearer and the sliver is what it leaves of something behind.
  cv::Mat red = blank(), yellow = blank();
  red(cv::Rect(143, 60, 20, 50)).setTo(255);
  yellow(cv::Rect(100, 40, 40, 120)).setTo(255);
  const auto reds = [&](json params) {
    int n = 0;
    for (const auto& b : extract({{"yellow", yellow}, {"red", red}}, std::move(params))) n += b.color == "red";
    return n;
  };
  EXPECT_EQ(reds(json::object()), 1) << "default: off";
  EXPECT_EQ(reds({{"side_cols", 4}}), 0);
  EXPECT_EQ(reds({{"side_cols", 2}}), 1) << "the gap is wider than 2 columns";
  // The same trashcan ending above the sliver's foot is farther: the sliver is in front of it.
  yellow = blank();
  yellow(cv::Rect(100, 20, 40, 80)).setTo(255);
  EXPECT_EQ(reds({{"side_cols", 4}}), 1);
  // Beside 24 of the sliver's 50 rows it hides no side (a corner); beside 25, half, it does.
  yellow = blank();
  yellow(cv::Rect(100, 86, 40, 74)).setTo(255);
  EXPECT_EQ(reds({{"side_cols", 4}}), 1);
  yellow(cv::Rect(100, 85, 40, 1)).setTo(255);
  EXPECT_EQ(reds({{"side_cols", 4}}), 0);
}

TEST(BlobExtract, SideCoverIsTheFractionOfASideANearerObjectHides) {
  // The sliver and trashcan of SideColsDropABlobWhoseSideANearerObjectHides: as a feature the
  // sliver stays, with the share of its rows the trashcan hides.
  cv::Mat red = blank(), yellow = blank();
  red(cv::Rect(143, 60, 20, 50)).setTo(255);
  yellow(cv::Rect(100, 40, 40, 120)).setTo(255);
  const auto cover = [&](json params) {
    std::optional<double> c;
    int reds = 0;
    for (const auto& b : extract({{"yellow", yellow}, {"red", red}}, std::move(params)))
      if (b.color == "red") c = b.side_cover, ++reds;
    EXPECT_EQ(reds, 1) << "a feature, not a filter";
    return c;
  };
  EXPECT_EQ(cover(json::object()), 1.0) << "default: 4 columns";
  EXPECT_EQ(cover({{"cover_cols", 2}}), 0.0) << "the gap is wider than 2 columns";
  EXPECT_EQ(cover({{"cover_cols", 0}}), std::nullopt) << "off";
  // 24 of its 50 rows beside the trashcan.
  yellow = blank();
  yellow(cv::Rect(100, 86, 40, 74)).setTo(255);
  EXPECT_DOUBLE_EQ(cover(json::object()).value(), 24.0 / 50.0);
  // The trashcan ending above the sliver's foot is farther: it hides nothing of the sliver.
  yellow = blank();
  yellow(cv::Rect(100, 20, 40, 80)).setTo(255);
  EXPECT_EQ(cover(json::object()), 0.0);
}

// Two overlapping rectangles of one colour: a farther one (columns 40..79, rows 20..79) and a
// nearer one in front of its lower right (columns 60..119, rows 50..129).
cv::Mat two_objects_of_one_colour() {
  cv::Mat m = blank();
  m(cv::Rect(40, 20, 40, 60)).setTo(255);
  m(cv::Rect(60, 50, 60, 80)).setTo(255);
  return m;
}

TEST(BlobExtract, SplitCutsTwoOverlappingObjectsOfOneColourAtTheirNotches) {
  const cv::Mat m = two_objects_of_one_colour();
  Blobs b = extract({{"blue", m}}, {{"split_solidity", 0.95}});
  ASSERT_EQ(b.size(), 3u);
  EXPECT_FALSE(b[0].part_of);
  EXPECT_EQ(b[0].size, 40 * 60 + 60 * 80 - 20 * 30);
  EXPECT_LT(*b[0].solidity, 0.95);
  // The cut runs from notch to notch, (80, 50) to (59, 80), across the overlap, which it shares
  // between the two: the nearer object keeps its box and all but about half of the overlap.
  const auto nearer = std::find_if(b.begin(), b.end(), [](const Blob& x) { return x.bbox[0] == 60; });
  const auto farther = std::find_if(b.begin(), b.end(), [](const Blob& x) { return x.bbox[0] == 40 && x.part_of; });
  ASSERT_NE(nearer, b.end());
  ASSERT_NE(farther, b.end());
  EXPECT_EQ(nearer->part_of, 0);
  EXPECT_EQ(farther->part_of, 0);
  EXPECT_EQ(nearer->bbox, (std::array<int, 4>{60, 50, 60, 80}));
  EXPECT_NEAR(nearer->size, 60 * 80 - 20 * 30 / 2, 40);
  EXPECT_GT(*nearer->solidity, 0.97);
  EXPECT_EQ(farther->bbox[1], 20);
  EXPECT_EQ(nearer->size + farther->size, b[0].size) << "the parts share the blob's pixels";
  EXPECT_EQ(nearer->color, "blue");
  // With the foot rule the farther part, whose foot stands on the nearer one, is dropped.
  b = extract({{"blue", m}}, {{"split_solidity", 0.95}, {"foot_rows", 4}});
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[1].bbox, (std::array<int, 4>{60, 50, 60, 80}));
}

TEST(BlobExtract, SplitPutsABottlesNeckBackOnItsBody) {
  // A bottle (neck 8 × 16 px over a body 21 × 54) beside a ball of its colour whose left edge
  // overlaps the body's right side from row 75 to 93, next to the shoulder. The deepest notches closest together are
  // the shoulders: the first cut takes the neck off (a cap, its foot on the rest of the blob), the second parts the
  // body from the ball. The neck put back on the body gives the bottle whole.
  cv::Mat m = blank();
  m(cv::Rect(103, 60, 8, 16)).setTo(255);
  m(cv::Rect(96, 76, 21, 54)).setTo(255);
  cv::circle(m, {136, 84}, 22, cv::Scalar(255), cv::FILLED);
  const Blobs b = extract({{"green", m}}, {{"split_solidity", 0.92}, {"foot_rows", 4}});
  ASSERT_EQ(b.size(), 4u);
  EXPECT_FALSE(b[0].part_of);
  const auto top_at = [&](int y) {
    return std::find_if(b.begin() + 1, b.end(), [&](const Blob& x) { return x.bbox[0] == 96 && x.bbox[1] == y; });
  };
  const auto bottle = top_at(60), body = top_at(75);
  ASSERT_NE(bottle, b.end()) << "the bottle with its neck";
  ASSERT_NE(body, b.end()) << "the body alone stays a part: what stands on it may be another object";
  EXPECT_EQ(bottle->part_of, 0);
  EXPECT_EQ(bottle->rejoins, body - b.begin()) << "the body's second reading, for the classifier";
  EXPECT_FALSE(body->rejoins);
  EXPECT_EQ(bottle->bbox[3], 70);
  EXPECT_NEAR(bottle->size, body->size + 8 * 15, 8) << "the body and the neck above its top row";
  const auto ball = std::find_if(b.begin() + 1, b.end(), [](const Blob& x) { return x.bbox[0] > 110; });
  ASSERT_NE(ball, b.end());
  EXPECT_NEAR(ball->eccentricity, 1.0, 0.1);
  // Without the foot rule nothing is dropped as a cap: the neck is a part of its own.
  const Blobs free = extract({{"green", m}}, {{"split_solidity", 0.92}});
  EXPECT_TRUE(std::any_of(free.begin(), free.end(), [](const Blob& x) {
    return x.part_of && x.bbox[1] == 60 && x.bbox[3] < 20;
  })) << "the neck";
  EXPECT_TRUE(std::none_of(free.begin(), free.end(),
                           [](const Blob& x) { return x.rejoins || (x.part_of && x.bbox[3] == 70); }));
  // Two such blobs: each second reading names a part of its own blob, which it contains.
  cv::Mat two = m.clone();
  m(cv::Rect(90, 55, 75, 80)).copyTo(two(cv::Rect(200, 105, 75, 80)));
  const Blobs both = extract({{"green", two}}, {{"split_solidity", 0.92}, {"foot_rows", 4}});
  int rejoined = 0;
  for (const Blob& x : both) {
    if (!x.rejoins) continue;
    ++rejoined;
    ASSERT_LT(static_cast<size_t>(*x.rejoins), both.size());
    const Blob& y = both[static_cast<size_t>(*x.rejoins)];
    EXPECT_EQ(y.part_of, x.part_of);
    EXPECT_FALSE(y.rejoins);
    EXPECT_LT(y.size, x.size);
    EXPECT_GE(y.bbox[0], x.bbox[0]);
    EXPECT_GT(y.bbox[1], x.bbox[1]) << "the cap is on top";
  }
  EXPECT_EQ(rejoined, 2);
}

TEST(BlobExtract, SplitLeavesSolidBlobsAndIsOffByDefault) {
  cv::Mat m = two_objects_of_one_colour();
  cv::circle(m, {220, 120}, 30, cv::Scalar(255), cv::FILLED);
  EXPECT_EQ(extract({{"blue", m}}).size(), 2u) << "default: no parts";
  const Blobs b = extract({{"blue", m}}, {{"split_solidity", 0.95}});
  ASSERT_EQ(b.size(), 4u);
  EXPECT_FALSE(b[0].part_of);
  EXPECT_FALSE(b[1].part_of);
  EXPECT_EQ(b[2].part_of, 0) << "parts follow every whole blob";
  EXPECT_EQ(b[3].part_of, 0) << "the disc (solidity above the bound) is not cut";
  EXPECT_EQ(extract({{"blue", m}}, {{"split_solidity", 0.8}}).size(), 2u)
      << "the two objects' solidity, 6600 / 8100, is above 0.8";
  EXPECT_EQ(extract({{"blue", m}}, {{"split_solidity", 0.95}, {"split_depth", 40}}).size(), 2u) << "no notch that deep";
}

TEST(BlobExtract, SplitNotchCutsASolidBlobWithADeepNotch) {
  // The two objects' blob is solid enough for a split_solidity of 0.8, but its notch (80, 50) lies
  // 24 px under the hull edge from (80, 20) to (120, 50), deep for a blob of √6600 = 81 px: a notch
  // of 0.3. The disc has none.
  cv::Mat m = two_objects_of_one_colour();
  cv::circle(m, {220, 120}, 30, cv::Scalar(255), cv::FILLED);
  const Blobs b = extract({{"blue", m}}, {{"split_solidity", 0.8}, {"split_notch", 0.1}});
  ASSERT_EQ(b.size(), 4u);
  EXPECT_NEAR(*b[0].notch, 24 / std::sqrt(6600.0), 1 / std::sqrt(6600.0));
  EXPECT_LT(*b[1].notch, 0.05);
  EXPECT_EQ(b[2].part_of, 0);
  EXPECT_EQ(b[3].part_of, 0);
  EXPECT_EQ(extract({{"blue", m}}, {{"split_notch", 0.1}}).size(), 4u) << "on its own, without split_solidity";
  EXPECT_EQ(extract({{"blue", m}}, {{"split_notch", 0.5}}).size(), 2u) << "no notch that deep";
}

TEST(BlobExtract, SizeLimitsChangeWhileActive) {
  NodeHarness h(builtin_registry(), "blob.extract");
  cv::Mat m = blank();
  m(cv::Rect(0, 0, 4, 4)).setTo(255);
  h.push("masks", Masks{{"red", m}});
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.out<Blobs>("blobs")->empty());
  h.set_param("min_size", 10);
  h.push("masks", Masks{{"red", m}});
  ASSERT_TRUE(h.step());
  EXPECT_EQ(h.out<Blobs>("blobs")->size(), 1u);
}

TEST(BlobExtract, OrderDoesNotDependOnOpenCVThreads) {
  // Many equal-sized squares over a frame large enough for OpenCV's parallel labelling.
  cv::Mat a(960, 1280, CV_8UC1, cv::Scalar(0)), b = a.clone();
  cv::RNG rng(13);
  for (int i = 0; i < 300; ++i) {
    cv::Mat& m = i % 2 ? a : b;
    const int s = 4 + (i % 3) * 2;
    m(cv::Rect(rng.uniform(0, 1270 - s), rng.uniform(0, 950 - s), s, s)).setTo(255);
  }
  const Masks masks{{"a", a}, {"b", b}};
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const Blobs one = extract(masks, {{"min_size", 1}, {"max_blobs", 100}});
  cv::setNumThreads(4);
  const Blobs four = extract(masks, {{"min_size", 1}, {"max_blobs", 100}});
  cv::setNumThreads(threads);
  ASSERT_EQ(one.size(), 100u);
  ASSERT_EQ(four.size(), one.size());
  for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(to_json(one[i]), to_json(four[i])) << i;
  for (size_t i = 1; i < one.size(); ++i) EXPECT_GE(one[i - 1].size, one[i].size);
}

// The run-based labelling against OpenCV's: connectedComponentsWithStats for the regions, sizes
// and boxes, the integer moment sums over its label image, and cv::moments of each region.
using Sums = std::array<int64_t, 10>;  // n, sx, sy, sxx, sxy, syy, x0, y0, x1, y1

std::vector<Sums> opencv_components(const cv::Mat& mask, int connectivity) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, connectivity, CV_32S);
  std::vector<Sums> out(static_cast<size_t>(std::max(n - 1, 0)), Sums{});
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (const int l = labels.at<int>(y, x); l > 0) {
        Sums& a = out[static_cast<size_t>(l - 1)];
        a[0] += 1, a[1] += x, a[2] += y, a[3] += int64_t{x} * x, a[4] += int64_t{x} * y, a[5] += int64_t{y} * y;
      }
  for (int l = 1; l < n; ++l) {
    Sums& a = out[static_cast<size_t>(l - 1)];
    const int* s = stats.ptr<int>(l);
    EXPECT_EQ(a[0], s[cv::CC_STAT_AREA]);
    a[6] = s[cv::CC_STAT_LEFT], a[7] = s[cv::CC_STAT_TOP];
    a[8] = a[6] + s[cv::CC_STAT_WIDTH], a[9] = a[7] + s[cv::CC_STAT_HEIGHT];
    const cv::Rect box(s[cv::CC_STAT_LEFT], s[cv::CC_STAT_TOP], s[cv::CC_STAT_WIDTH], s[cv::CC_STAT_HEIGHT]);
    const cv::Moments m = cv::moments(labels(box) == l, true);  // box-relative, in double
    EXPECT_EQ(m.m00, static_cast<double>(a[0]));
    EXPECT_NEAR(m.m10 + box.x * m.m00, static_cast<double>(a[1]), 1e-6 * static_cast<double>(a[1]) + 1e-9);
    EXPECT_NEAR(m.m01 + box.y * m.m00, static_cast<double>(a[2]), 1e-6 * static_cast<double>(a[2]) + 1e-9);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Sums> run_sums(const cv::Mat& mask, int connectivity) {
  std::vector<ops::RunComponent> c;
  ops::run_components(mask, connectivity, c);
  std::vector<Sums> out;
  for (const auto& r : c) out.push_back({r.n, r.sx, r.sy, r.sxx, r.sxy, r.syy, r.x0, r.y0, r.x1, r.y1});
  std::sort(out.begin(), out.end());
  return out;
}

// The runs run_components hands out cover every set pixel once, and their components are
// OpenCV's regions (the same partition of the pixels) with their pixel counts.
void expect_runs_label_the_mask(const cv::Mat& mask, int connectivity, const std::string& what) {
  std::vector<ops::RunComponent> components;
  std::vector<ops::ComponentRun> runs;
  ops::run_components(mask, connectivity, components, &runs);
  cv::Mat theirs, ours(mask.size(), CV_32S, cv::Scalar(0));
  cv::connectedComponents(mask, theirs, connectivity, CV_32S);
  std::vector<int64_t> n(components.size(), 0);
  for (const auto& r : runs) {
    ASSERT_TRUE(r.component >= 0 && static_cast<size_t>(r.component) < components.size()) << what;
    ASSERT_TRUE(r.y >= 0 && r.y < mask.rows && r.s >= 0 && r.s < r.e && r.e <= mask.cols) << what;
    for (int x = r.s; x < r.e; ++x) {
      ASSERT_EQ(ours.at<int>(r.y, x), 0) << what << ": pixel " << x << "," << r.y << " in two runs";
      ours.at<int>(r.y, x) = r.component + 1;
    }
    n[static_cast<size_t>(r.component)] += r.e - r.s;
  }
  for (size_t c = 0; c < components.size(); ++c) EXPECT_EQ(n[c], components[c].n) << what << ", component " << c;
  std::map<int, int> to_theirs, to_ours;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const int o = ours.at<int>(y, x), t = theirs.at<int>(y, x);
      ASSERT_EQ(o != 0, mask.at<uchar>(y, x) != 0) << what << ": pixel " << x << "," << y;
      if (o == 0) continue;
      ASSERT_EQ(to_theirs.emplace(o, t).first->second, t) << what << ": one run component, two regions";
      ASSERT_EQ(to_ours.emplace(t, o).first->second, o) << what << ": one region, two run components";
    }
}

void expect_same_components(const cv::Mat& mask, const std::string& what) {
  for (int connectivity : {4, 8}) {
    expect_runs_label_the_mask(mask, connectivity, what);
    const auto ours = run_sums(mask, connectivity), theirs = opencv_components(mask, connectivity);
    ASSERT_EQ(ours.size(), theirs.size()) << what << ", connectivity " << connectivity;
    for (size_t i = 0; i < ours.size(); ++i)
      ASSERT_EQ(ours[i], theirs[i]) << what << ", connectivity " << connectivity << ", component " << i;
  }
}

TEST(BlobExtract, RunLabellingEqualsConnectedComponentsAndMoments) {
  cv::RNG rng(21);
  // Noise of every density (specks, diagonal chains, one solid region), odd widths, values other than 255.
  for (int i = 0; i < 40; ++i) {
    const int w = 1 + rng.uniform(0, 200) + (i % 4 == 0 ? 64 : 0), h = 1 + rng.uniform(0, 60);
    cv::Mat noise(h, w, CV_8UC1), m;
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::threshold(noise, m, rng.uniform(0, 256), i % 5 == 0 ? 1 : 255, cv::THRESH_BINARY);
    expect_same_components(m, "random " + std::to_string(w) + "x" + std::to_string(h));
  }
  // Shapes and noise on a frame of the camera's size, and a region of it (rows not continuous).
  cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(0)), noise(480, 640, CV_8UC1);
  for (int i = 0; i < 30; ++i)
    cv::circle(frame, {rng.uniform(0, 640), rng.uniform(0, 480)}, rng.uniform(1, 60), 255, cv::FILLED);
  cv::line(frame, {0, 0}, {639, 479}, 255);
  frame.row(479).setTo(255), frame.col(0).setTo(255), frame.col(639).setTo(255);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  frame.setTo(0, noise > 230);
  frame.setTo(255, noise < 20);
  expect_same_components(frame, "640x480 shapes and noise");
  expect_same_components(frame(cv::Rect(3, 5, 601, 411)), "ROI");
  expect_same_components(cv::Mat(7, 130, CV_8UC1, cv::Scalar(255)), "all set");
  expect_same_components(cv::Mat(7, 130, CV_8UC1, cv::Scalar(0)), "empty");
  cv::Mat checker(16, 70, CV_8UC1);
  for (int y = 0; y < checker.rows; ++y)
    for (int x = 0; x < checker.cols; ++x) checker.at<uchar>(y, x) = (x + y) % 2 ? 255 : 0;
  expect_same_components(checker, "checkerboard");  // one region for 8, every pixel for 4
}

TEST(BlobExtract, SolidityIsTheShareOfTheConvexHull) {
  cv::Mat rect = blank(), l = blank(), disc = blank(), pair = blank();
  rect(cv::Rect(10, 10, 30, 20)).setTo(255);
  // An L of 700 pixels: post 10 x 40, arm 40 x 10; its hull (pixel squares) has the corners
  // (0,0) (40,0) (40,10) (10,40) (0,40) from its top left: area 1150.
  l(cv::Rect(100, 40, 10, 40)).setTo(255);
  l(cv::Rect(100, 40, 40, 10)).setTo(255);
  cv::circle(disc, {60, 60}, 20, 255, cv::FILLED);
  cv::circle(pair, {60, 60}, 20, 255, cv::FILLED);  // two balls overlapping in the image
  cv::circle(pair, {90, 70}, 20, 255, cv::FILLED);
  const auto solidity = [](const cv::Mat& m) {
    Blobs b = extract({{"red", m}});
    EXPECT_EQ(b.size(), 1u);
    return b.empty() || !b[0].solidity ? -1.0 : *b[0].solidity;
  };
  EXPECT_DOUBLE_EQ(solidity(rect), 1.0);
  EXPECT_NEAR(solidity(l), 700.0 / 1150.0, 1e-12);
  EXPECT_GT(solidity(disc), 0.95);
  EXPECT_LT(solidity(pair), 0.93);
  EXPECT_GT(solidity(pair), 0.8);
}

TEST(BlobExtract, NotchIsTheDeepestDentOfTheOutlineNotAHole) {
  cv::Mat rect = blank(), disc = blank(), step = blank(), ring = blank(), u = blank();
  rect(cv::Rect(10, 10, 30, 20)).setTo(255);
  cv::circle(disc, {60, 60}, 20, 255, cv::FILLED);
  // Two 20 x 40 rectangles overlapping, the right one 10 px right and 16 px lower (a nearer
  // object before a farther one): the inner corners (120, 56) and (110, 80) lie
  // 10 * 16 / hypot(10, 16) = 8.5 px under the hull's edges.
  step(cv::Rect(100, 40, 20, 40)).setTo(255);
  step(cv::Rect(110, 56, 20, 40)).setTo(255);
  // A disc with a hole (a trashcan's dark band): the hole is no notch of the outline.
  cv::circle(ring, {60, 60}, 20, 255, cv::FILLED);
  cv::circle(ring, {60, 60}, 8, 0, cv::FILLED);
  // A U: 40 x 40 with a slot 10 wide and 30 deep from the top.
  u(cv::Rect(100, 100, 40, 40)).setTo(255);
  u(cv::Rect(115, 100, 10, 30)).setTo(0);
  const auto notch = [](const cv::Mat& m) {
    Blobs b = extract({{"red", m}});
    EXPECT_EQ(b.size(), 1u);
    return b.empty() || !b[0].notch ? -1.0 : *b[0].notch;
  };
  EXPECT_DOUBLE_EQ(notch(rect), 0.0);
  EXPECT_LT(notch(disc), 1.0 / 35);  // the staircase of the raster: under a pixel
  EXPECT_LT(notch(ring), 1.0 / 30);
  EXPECT_NEAR(notch(u), 30.0 / std::sqrt(40 * 40 - 10 * 30), 0.5 / 36);
  const double size = 2 * 20 * 40 - 10 * 24;
  EXPECT_NEAR(notch(step), 160 / std::hypot(10.0, 16.0) / std::sqrt(size), 1 / std::sqrt(size));
}

TEST(BlobExtract, FourConnectivitySplitsDiagonalNeighbours) {
  cv::Mat m = blank(20, 20);
  m(cv::Rect(2, 2, 3, 3)).setTo(255);
  m(cv::Rect(5, 5, 3, 3)).setTo(255);  // touches the first square at a corner only
  EXPECT_EQ(extract({{"red", m}}, {{"min_size", 1}}).size(), 1u);
  EXPECT_EQ(extract({{"red", m}}, {{"min_size", 1}, {"connectivity", "4"}}).size(), 2u);
}

// A board of w × h metres standing on the floor, facing the camera (its plane perpendicular to
// the optical axis, its bottom edge on the floor through `foot`), rendered through pixel_ray
// inside `window` (the rest of the frame stays empty: unoptimised Eigen is slow per pixel).
cv::Mat render_board(const CameraView& view, const Eigen::Vector3d& foot, double w, double h, cv::Size size,
                     cv::Rect window) {
  const Eigen::Matrix3d R = view.optical_to_world.linear();
  const Eigen::Vector3d n = R.col(2), right = R.col(0), down = R.col(1), c = camera_centre(view);
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));
  for (int v = window.y; v < window.y + window.height; ++v)
    for (int u = window.x; u < window.x + window.width; ++u) {
      const Eigen::Vector3d d = pixel_ray(view, u, v);
      const Eigen::Vector3d p = c + d * (n.dot(foot - c) / n.dot(d)) - foot;
      if (std::abs(p.dot(right)) <= w / 2 && -p.dot(down) >= 0 && -p.dot(down) <= h) m.at<uchar>(v, u) = 255;
    }
  return m;
}

TEST(BlobExtract, RealsizeOfABoardStandingOnTheFloor) {
  const std::string robot_file = FOVEA_SOURCE_DIR "/graphs/robots/b21.json";
  RobotDescription robot;
  ASSERT_TRUE(load_robot_description(robot_file, robot).empty());
  NodeHarness h(builtin_registry(), "blob.extract", {{"robot", robot_file}, {"min_size", 1}});
  for (double tilt : {-0.35, -0.6}) {
    auto meta = std::make_shared<WaveMeta>();
    meta->pose.tilt = tilt;
    meta->pose.pan = 0.2;
    auto view = camera_view(robot, meta->pose);
    ASSERT_TRUE(view);
    const auto foot = floor_point(*view, robot.left.width / 2.0, robot.left.height * 0.8);
    ASSERT_TRUE(foot);
    const cv::Rect window(180, 180, 280, 230);
    const cv::Mat board = render_board(*view, *foot, 0.4, 0.3, {robot.left.width, robot.left.height}, window);
    cv::Mat inner = board.clone();
    inner(window + cv::Point(1, 1) - cv::Size(2, 2)).setTo(0);
    ASSERT_EQ(cv::countNonZero(inner), 0) << "the board reaches the window's border";
    h.push_packet("masks", Packet::make<Masks>(meta, Masks{{"white", board}}));
    ASSERT_TRUE(h.step()) << h.error();
    const Blobs& b = *h.out<Blobs>("blobs");
    ASSERT_EQ(b.size(), 1u);
    ASSERT_TRUE(b[0].realsize);
    EXPECT_NEAR(*b[0].realsize, 0.12, 0.12 * 0.03) << "tilt " << tilt;
  }
  // Without a tilt in the pose there is no view, so no realsize.
  cv::Mat m = blank();
  m(cv::Rect(0, 0, 10, 10)).setTo(255);
  h.push("masks", Masks{{"red", m}});
  ASSERT_TRUE(h.step());
  EXPECT_FALSE(h.out<Blobs>("blobs")->at(0).realsize);
}

TEST(BlobExtract, BadRobotDescriptionIsAConfigError) {
  auto make = [] { NodeHarness h(builtin_registry(), "blob.extract", {{"robot", "/nonexistent/robot.json"}}); };
  EXPECT_THROW(make(), ConfigError);
}

}  // namespace
}  // namespace fovea::testing
