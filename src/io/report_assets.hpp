#pragma once
// The report page's assets (report_html.cpp embeds them in index.html): its stylesheet, and
// its script that counts the figures shown and gives each embedded figure a read-out of the
// nearest samples and an x zoom.

namespace airsusp::io {

const char* report_style();
const char* report_script();

}  // namespace airsusp::io
