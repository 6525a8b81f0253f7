// The pattern chart: one small scene in all 256 patterns, as a labelled 16x16 contact sheet.
#pragma once
