# make figures: renders the thesis's chapter 5 experiments as contact sheets
# in docs/figures (tools/figures.c; docs/cameras.md, "Chapter 5 reproduced" shows them). The tool
# links the public library only. test-fast builds it, so it keeps compiling.

FIG_SRC := $(sort $(wildcard tools/figures*.c tools/contact_sheet*.c))
FIG_OBJ := $(FIG_SRC:%.c=$(BUILD)/obj/%.o)

.PHONY: figures

$(BUILD)/figures: $(FIG_OBJ) $(BUILD)/libsewerrt.a
	$(CC) $(OPT) $^ -o $@ $(LDLIBS_ALL)

figures: deps $(BUILD)/figures
	$(BUILD)/figures docs/figures

test-fast: $(BUILD)/figures

-include $(FIG_OBJ:.o=.d)
