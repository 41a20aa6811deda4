// PathLab's viewer page: one WebSocket to the server, up to six panes rendering the same
// scene with their own estimator settings, tonemapped in the browser.
//
// The modules, by concern (the shared state is state.js, imported by each):
//   connection.js  the WebSocket, the messages sent and received
//   panes.js       the panes and their heads     form.js     the settings form, from the welcome
//   presets.js     the comparisons of the Preset menu
//   layout.js      the pane grid, phones          view.js     zoom, exposure, views, drawing
//   pointer.js     pan, zoom, hover, inspect      stats.js    the statistics and the plot
//   keys.js        the keys                       lecture.js  presentation, lecture, class link
//   compare.js     the panes compared: A − B, A / B   save.js   PNG, EXR, CSV of a pane
//   instructor.js  the instructor's panel
//   parameters.js  the scene's parameters, the preview while something moves
//   camera.js      orbit, pan and dolly the camera    opened.js   a scene opened from a file

import { query } from "./state.js";
import { connect } from "./connection.js";
import { wireForm } from "./form.js";
import { buildPanes } from "./panes.js";
import { wireView } from "./view.js";
import { wireStats } from "./stats.js";
import { wireKeys } from "./keys.js";
import { wireScreens } from "./lecture.js";
import { startInstructorPanel } from "./instructor.js";
import { wireSave } from "./save.js";
import { wireParameters } from "./parameters.js";
import { wireCamera } from "./camera.js";
import { wireOpen } from "./opened.js";

if (query.get("instructor") === "1") startInstructorPanel();
wireForm();
wireView();
wireStats();
wireKeys();
wireSave();
wireParameters();
wireCamera();
wireOpen();
wireScreens();
buildPanes();
connect();
