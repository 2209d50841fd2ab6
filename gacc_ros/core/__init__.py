"""What every layer above shares and nothing below it defines: the batch-first array layout
(`layout`), the action and behaviour categories (`actions`, sections 3.3.5 and 3.4) and the
specialization metric (`specialization`, equation 1 and section 3.4)."""
