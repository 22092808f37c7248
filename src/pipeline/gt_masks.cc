// SPDX-License-Identifier: Apache-2.0
// Placeholder: `obscura gt-masks` logic (helper RPT, this session).
