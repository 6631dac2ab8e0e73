# Inline diagrams nested past the loader's in-place budget (io/deep_stack.h):
# read again on the deep stack.
blockwork: 1
name: deep
blocks: [{name: d1, diagram: {blocks: [{name: d2, diagram: {blocks: [{name: d3, diagram: {blocks: [{name: d4, diagram: {blocks: [{name: d5, diagram: {blocks: [{name: d6, diagram: {blocks: [{name: d7, diagram: {blocks: [{name: d8, diagram: {blocks: [{name: d9, diagram: {blocks: [{name: d10, diagram: {blocks: [{name: d11, diagram: {blocks: [{name: d12, diagram: {blocks: [{name: d13, diagram: {blocks: [{name: d14, diagram: {blocks: [{name: d15, diagram: {blocks: [{name: d16, diagram: {blocks: [{name: d17, diagram: {blocks: [{name: d18, diagram: {blocks: [{name: d19, diagram: {blocks: [{name: d20, diagram: {blocks: [{name: c, type: constant, parameters: {value: 2}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]}}]
