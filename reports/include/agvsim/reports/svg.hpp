// A small SVG writer: shapes, text, groups and markers appended to one
// document, in pixel coordinates (y down, as SVG has it). Callers that draw
// in metres convert first (see layout_map.hpp). Text and attribute values are
// XML-escaped, so ids from user files cannot break the document.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace agvsim {

// A generous guess of the width of `text` at font_size_px in the documents'
// sans-serif font, from its number of characters (there are no font metrics
// at hand): for making room, e.g. a legend column wide enough for its entries.
double estimated_text_width_px(std::string_view text, double font_size_px);

// "<" -> "&lt;" and so on for &, <, >, " and '; a control character XML 1.0
// does not allow (all below 0x20 but tab, LF, CR) becomes its Unicode control
// picture (0x01 -> U+2401), a byte that is not UTF-8 becomes U+FFFD; other
// characters pass as they are. So any id gives well-formed XML.
std::string xml_escape(std::string_view text);

struct SvgPoint {
  double x_px = 0.0;
  double y_px = 0.0;
};

// Presentation attributes; an empty string leaves the attribute out, so the
// value inherits from the enclosing group.
struct SvgStyle {
  std::string fill;
  std::string stroke;
  double stroke_width_px = 0.0;  // 0: attribute left out
  double opacity = 1.0;          // 1: attribute left out
  std::string dash_array;        // e.g. "4 2"
  std::string marker_mid;        // id of a marker drawn at inner polyline vertices
  std::string css_class;
};

// Shorthands for the usual cases; set further fields on the result.
SvgStyle fill_style(std::string_view fill, std::string_view stroke = {}, double stroke_width_px = 0.0);
SvgStyle stroke_style(std::string_view stroke, double stroke_width_px);

struct SvgTextStyle {
  double font_size_px = 10.0;
  std::string fill = "#222";
  std::string anchor = "start";  // start | middle | end
  std::string font_weight;       // e.g. "bold"
  double rotate_deg = 0.0;       // about the anchor point
  std::string halo;              // outline colour that keeps text readable over lines
};

SvgTextStyle text_style(double font_size_px, std::string_view fill,
                        std::string_view anchor = "start", std::string_view font_weight = {});

class SvgDocument {
 public:
  // width x height pixels, viewBox "0 0 width height".
  SvgDocument(double width_px, double height_px);

  // <title> of the document (tooltip, accessibility), written first.
  void title(std::string_view text);
  // A rectangle of `colour` under everything, as large as the finished document.
  void background(std::string_view colour);
  // Makes the document at least this large (it never shrinks), for drawings
  // that learn how much room their legend needs only once it is drawn.
  void grow_to(double width_px, double height_px);
  double width_px() const { return width_px_; }
  double height_px() const { return height_px_; }
  // An arrowhead <marker> usable by SvgStyle::marker_mid, pointing along the path.
  void arrow_marker(std::string_view id, std::string_view colour, double size_px);

  void begin_group(const SvgStyle& style = {}, std::string_view id = {});
  void end_group();

  void rect(double x_px, double y_px, double width_px, double height_px, const SvgStyle& style);
  void circle(double cx_px, double cy_px, double r_px, const SvgStyle& style);
  void line(SvgPoint a, SvgPoint b, const SvgStyle& style);
  void polyline(std::span<const SvgPoint> points, const SvgStyle& style);
  void text(double x_px, double y_px, std::string_view content, const SvgTextStyle& style);

  // Closes any groups still open and returns the whole document.
  std::string finish();

 private:
  std::string title_;  // <title> element, or empty
  std::string background_;  // fill colour, or empty
  std::string defs_;
  std::string body_;
  int open_groups_ = 0;
  double width_px_;
  double height_px_;
};

}  // namespace agvsim
